// The built-in motion: a walk around a circle on the Axis Studio skeleton. Hips travel forward
// (+Z of the character) and bob, legs and arms swing in opposition, knees and elbows bend the
// right way, so a wrong axis or mirrored limb in a retarget is obvious at a glance.
#pragma once

#include "core/sim/skeleton_pose.h"

namespace axis {

// The pose of avatar `avatar` (each walks its own circle, out of phase) at `seconds`. The hips
// height keeps the lowest heel or toe on the floor (y = 0): never below it, at most ~2 cm above.
void procedural_walk(double seconds, int avatar, SkeletonPose& out);

// The floor contact points of a foot, from its global rotation and position (cm, Axis space).
glm::vec3 toe_point(const glm::quat& foot_rotation, const glm::vec3& foot_position);
glm::vec3 heel_point(const glm::quat& foot_rotation, const glm::vec3& foot_position);

} // namespace axis
