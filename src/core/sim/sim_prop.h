// The simulator's generation C extras: a stick held in the right hand as rigid body 1, and the
// feet reported as grounded while they are near the floor (protocol.md §2.4.1).
#pragma once

#include "core/protocol/gen_c_sections.h"
#include "core/sim/skeleton_pose.h"

namespace axis {

constexpr int32_t kSimPropId = 1;
// The stick's centre, in the right hand's frame (cm): along the hand, a little in front.
constexpr glm::vec3 kSimPropOffset{8.0f, 0.0f, 4.0f};

// Fills `out` from the pose: the prop follows the right hand; a foot whose global height is
// under 12 cm is grounded.
void simulate_gen_c_sections(const SkeletonPose& pose, GenCSections& out);

} // namespace axis
