// Which target bone each of the 59 Axis source bones drives.
#pragma once

#include "core/protocol/bone_table.h"
#include "target_skeleton.h"

#include <array>
#include <string_view>

namespace axis {

struct BoneMapping {
    std::array<int, kBoneCount> target; // target bone index per source bone, -1 when unmapped

    BoneMapping() { target.fill(-1); }
    // Maps by name; false when the name is not a bone of `skeleton` (then the source stays unmapped).
    bool set(int source_bone, std::string_view target_name, const TargetSkeleton& skeleton);
    // -1, or the source bone that drives `target_bone`.
    int source_of(int target_bone) const;
    int mapped_count() const;
};

} // namespace axis
