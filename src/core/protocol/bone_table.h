// The two 59-joint source skeletons that Axis software streams (docs/protocol.md §5).
#pragma once

#include <array>
#include <glm/vec3.hpp>
#include <string_view>

namespace axis {

constexpr int kBoneCount = 59;

enum class SkeletonKind {
    AxisStudio, // Neck, Neck1, Head; shoulders under Spine2
    AxisNeuron, // legacy: Spine3, Neck, Head; shoulders under Spine3
};

struct BoneTable {
    SkeletonKind kind;
    std::array<std::string_view, kBoneCount> names;
    std::array<int, kBoneCount> parents; // -1 for Hips
    // Standard rest offsets from the parent, in cm, Axis space (Hips: its height above the floor).
    // Used when the stream carries no displacement. From the Axis Studio PNS / PN Pro templates.
    std::array<glm::vec3, kBoneCount> rest_offsets;
};

const BoneTable& bone_table(SkeletonKind kind);

// Index of the bone called `name` in that skeleton, or -1.
int find_bone(SkeletonKind kind, std::string_view name);

// Axis Neuron calc frames order body parts differently from the BVH payload (docs/protocol.md §5.3).
// Maps a legacy calc body-part index to the BVH joint index.
int legacy_calc_to_bvh_index(int calc_index);

} // namespace axis
