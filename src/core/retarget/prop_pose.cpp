#include "prop_pose.h"

#include "core/retarget/axis_space.h"

namespace axis {

PropPose prop_pose(const RigidBody& body) {
    PropPose out;
    out.id = body.id;
    out.position = axis_to_godot_position(body.position);
    const glm::quat q = axis_to_godot_rotation(body.rotation);
    const float length = glm::length(q);
    out.rotation = length > 1e-6f ? q / length : glm::quat(1, 0, 0, 0);
    return out;
}

void PropPoses::assign(const GenCSections& sections) {
    count = sections.rigid_count < kKeptRigidBodies ? sections.rigid_count : uint32_t(kKeptRigidBodies);
    for (uint32_t i = 0; i < count; ++i) {
        bodies[i] = prop_pose(sections.rigid[i]);
    }
}

const PropPose* PropPoses::find(int32_t id) const {
    for (uint32_t i = 0; i < count; ++i) {
        if (bodies[i].id == id) {
            return &bodies[i];
        }
    }
    return nullptr;
}

} // namespace axis
