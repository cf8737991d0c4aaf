// What makes a bone map (Axis bone name -> target bone name) usable, checked before driving a rig:
// the bones a humanoid needs, names that exist on both sides, no target used twice, and a parent
// order the retargeter can follow. Also the Axis bone name lists the mapping UI shows, per
// skeleton kind (Axis Studio has Neck1, Axis Neuron has Spine3).
#pragma once

#include "core/protocol/bone_table.h"
#include "target_skeleton.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace axis {

// Bones a humanoid cannot be driven without (the others fold into their mapped neighbours). The
// names are the same in both skeleton kinds.
const std::vector<std::string_view>& required_bones();

// Axis bone names of `kind` whose bone_group() is in `groups` (BoneGroup bits), bone-table order.
std::vector<std::string_view> axis_bone_names(SkeletonKind kind, uint32_t groups);

struct MappingEntry {
    std::string axis_bone;
    std::string target_bone; // empty: unmapped
};

// Every problem of `map` for a stream of `kind`, one readable sentence each; empty when usable.
// With a target skeleton (named `target_name` in the messages), also the target-side checks.
std::vector<std::string> validate_mapping(SkeletonKind kind, const std::vector<MappingEntry>& map,
                                          const TargetSkeleton* target = nullptr,
                                          std::string_view target_name = "the skeleton");

// The warning for a map made for one skeleton kind and driven by a stream of the other; empty when
// they agree.
std::string skeleton_kind_mismatch(SkeletonKind mapped_for, SkeletonKind streamed);

std::string_view skeleton_kind_name(SkeletonKind kind);

} // namespace axis
