// A pose of the 59-joint Axis skeleton in parent-relative terms, the way a BVH row encodes it:
// local offsets in cm (Hips: its position in Axis space) and local rotations.
#pragma once

#include "core/protocol/bone_table.h"

#include <array>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace axis {

struct SkeletonPose {
    std::array<glm::vec3, kBoneCount> offset{};
    std::array<glm::quat, kBoneCount> rotation{};

    // Global rotation and position (cm) of every bone, parents first (bone table order).
    void global(const BoneTable& table, std::array<glm::quat, kBoneCount>& rot,
                std::array<glm::vec3, kBoneCount>& pos) const;
};

} // namespace axis
