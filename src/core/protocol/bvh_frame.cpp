#include "bvh_frame.h"

namespace axis {

namespace {
int reference_values(const BvhFrame& f) {
    return f.with_ref ? 6 : 0;
}
} // namespace

int BvhFrame::joint_count() const {
    int body = int(data_count) - reference_values(*this);
    if (body <= 0) {
        return 0;
    }
    // Without displacement only Hips carries a position: 6 + 3 * (joints - 1) values.
    return with_disp ? body / 6 : (body >= 6 ? (body - 3) / 3 : 0);
}

int BvhFrame::value_offset(int bone) const {
    int ref = reference_values(*this);
    if (with_disp) {
        return ref + 6 * bone;
    }
    return bone == 0 ? ref : ref + 3 + 3 * bone;
}

bool BvhFrame::has_position(int bone) const {
    return bone >= 0 && bone < joint_count() && (bone == 0 || with_disp);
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
    int at = value_offset(bone) + (has_position(bone) ? 3 : 0);
    const float* v = values.data() + at;
    return {v[0], v[1], v[2]};
}

glm::quat BvhFrame::rotation(int bone, RotationOrder order) const {
    if (bone < 0 || bone >= joint_count()) {
        return glm::quat(1, 0, 0, 0);
    }
    return euler_to_quat(euler(bone), order);
}

void BvhFrame::rotations(glm::quat* out, int count, RotationOrder order) const {
    const int joints = joint_count();
    const int n = count < joints ? count : joints;
    const float* v = values.data() + (with_ref ? 6 : 0);
    for (int bone = 0; bone < n; ++bone) {
        // Hips always carries a position; the others only with displacement.
        const float* e = v + (with_disp ? 6 * bone + 3 : (bone == 0 ? 3 : 3 + 3 * bone));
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
