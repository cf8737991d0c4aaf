// The one conversion from Axis space to Godot space, used by everything downstream.
//
// Axis space (BVH stream and files, docs/protocol.md §6): Y up, +Z the character's forward, +X the
// character's left, centimetres, right-handed.
// Godot space (SkeletonProfileHumanoid reference pose): Y up, the character faces +Z, right-handed,
// so the character's left is +X (the viewer's right when the default camera looks down -Z), metres.
//
// Both frames are the same right-handed left-up-forward frame, so the rotation part of the mapping is
// the identity and only the unit changes. This is written down here once, and
// tests/retarget/test_axis_space.cpp proves it with a known pose (a raised left arm ends at +X, +Y).
// Rigs whose skeleton space is another frame (Z up, facing -Z or +-X) are handled by the rig frame
// (rig_frame.h), not here.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace axis {

constexpr float kAxisUnitToMetres = 0.01f;

inline glm::vec3 axis_to_godot_position(const glm::vec3& axis_cm) {
    return axis_cm * kAxisUnitToMetres;
}
inline glm::quat axis_to_godot_rotation(const glm::quat& axis_q) {
    return axis_q;
}
inline glm::vec3 godot_to_axis_position(const glm::vec3& godot_m) {
    return godot_m / kAxisUnitToMetres;
}
inline glm::quat godot_to_axis_rotation(const glm::quat& godot_q) {
    return godot_q;
}

} // namespace axis
