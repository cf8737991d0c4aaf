#include "bvh_frame.h"

namespace axis {

int BvhFrame::joint_count() const {
    return layout().joint_count(data_count);
}

int BvhFrame::value_offset(int bone) const {
    return layout().offset(bone);
}

bool BvhFrame::has_position(int bone) const {
    return bone >= 0 && bone < joint_count() && layout().has_position(bone);
}

glm::vec3 BvhFrame::position(int bone) const {
    if (!has_position(bone)) {
        return glm::vec3(0);
    }
    const float* v = values.data() + value_offset(bone);
    return {v[0], v[1], v[2]};
}

glm::vec3 BvhFrame::euler(int bone) const {
    if (bone < 0 || bone >= joint_count()) {
        return glm::vec3(0);
    }
    const float* v = values.data() + layout().rotation_offset(bone);
    return {v[0], v[1], v[2]};
}

glm::quat BvhFrame::rotation(int bone, RotationOrder order) const {
    if (bone < 0 || bone >= joint_count()) {
        return glm::quat(1, 0, 0, 0);
    }
    return euler_to_quat(euler(bone), order);
}

void BvhFrame::rotations(glm::quat* out, int count, RotationOrder order) const {
    const BvhLayout l = layout();
    const int joints = l.joint_count(data_count);
    const int n = count < joints ? count : joints;
    for (int bone = 0; bone < n; ++bone) {
        const float* e = values.data() + l.rotation_offset(bone);
        out[bone] = euler_to_quat(glm::vec3(e[0], e[1], e[2]), order);
    }
    for (int bone = n < 0 ? 0 : n; bone < count; ++bone) {
        out[bone] = glm::quat(1, 0, 0, 0);
    }
}

glm::vec3 BvhFrame::reference_position() const {
    if (!with_ref || data_count < 6) {
        return glm::vec3(0);
    }
    return {values[0], values[1], values[2]};
}

glm::vec3 BvhFrame::reference_euler() const {
    if (!with_ref || data_count < 6) {
        return glm::vec3(0);
    }
    return {values[3], values[4], values[5]};
}

} // namespace axis
