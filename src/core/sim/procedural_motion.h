// The built-in motion: a walk around a circle on the Axis Studio skeleton. Hips travel forward
// (+Z of the character) and bob, legs and arms swing in opposition, knees and elbows bend the
// right way, so a wrong axis or mirrored limb in a retarget is obvious at a glance.
#pragma once

#include "core/sim/skeleton_pose.h"

namespace axis {

// The pose of avatar `avatar` (each walks its own circle, out of phase) at `seconds`.
void procedural_walk(double seconds, int avatar, SkeletonPose& out);

} // namespace axis
