// Maps the Axis bones onto a target skeleton by name: Axis names, SkeletonProfileHumanoid,
// Mixamo (mixamorig:LeftArm), Unity / VRM humanoid, and common Blender conventions (upper_arm.L,
// thigh_r, Spine.001). Finger, spine and neck chains are matched by their order along the chain,
// so metacarpal / proximal / intermediate / distal and 1 / 2 / 3 numbering all work.
#pragma once

#include "bone_mapping.h"
#include "target_skeleton.h"

#include <array>
#include <vector>

namespace axis {

struct AutoMapResult {
    BoneMapping mapping;
    // Confidence per source bone: 1 the exact Axis name, 0.9 a known synonym, 0.8 matched by position
    // along a chain, 0 unmapped.
    std::array<float, kBoneCount> score{};
    std::vector<int> unmapped_source; // source bones with no target
    std::vector<int> unmapped_target; // target bones no source drives
};

// Never maps one target bone twice.
AutoMapResult auto_map(SkeletonKind kind, const TargetSkeleton& target);

} // namespace axis
