// The Axis source skeleton (59 joints) in Godot space: parents, rest offsets in metres, and the
// rotation order of the Euler channels.
#pragma once

#include "core/io/bvh_file.h"
#include "core/protocol/bone_table.h"
#include "core/protocol/rotation_order.h"

#include <array>
#include <glm/vec3.hpp>
#include <string>

namespace axis {

struct SourceSkeleton {
    SkeletonKind kind = SkeletonKind::AxisStudio;
    RotationOrder order = kDefaultRotationOrder;
    std::array<int, kBoneCount> parents{};
    // Offset of each joint from its parent in metres, Godot space; for Hips, its rest position
    // (x = z = 0, y = hips height above the floor).
    std::array<glm::vec3, kBoneCount> rest_offsets{};

    // The built-in standard offsets of bone_table(kind).rest_offsets.
    static SourceSkeleton standard(SkeletonKind kind, RotationOrder order = kDefaultRotationOrder);

    // Offsets from a BVH hierarchy (Axis Studio / Axis Neuron export or template), matched by joint
    // name; every one of the 59 joints must be present with the parent bone_table(kind) gives it.
    bool set_from_bvh(const BvhFile& file, std::string* error = nullptr);

    float hips_height() const { return rest_offsets[0].y; }
};

} // namespace axis
