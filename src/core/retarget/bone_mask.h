// Groups of source bones that can be switched off together (for rigs without fingers, or to drive
// only the body).
#pragma once

#include "core/protocol/bone_table.h"

#include <cstdint>

namespace axis {

enum BoneGroup : uint32_t {
    kGroupBody = 1u << 0, // everything that is not a hand's finger or metacarpal
    kGroupLeftThumb = 1u << 1,
    kGroupLeftIndex = 1u << 2,
    kGroupLeftMiddle = 1u << 3,
    kGroupLeftRing = 1u << 4,
    kGroupLeftPinky = 1u << 5,
    kGroupRightThumb = 1u << 6,
    kGroupRightIndex = 1u << 7,
    kGroupRightMiddle = 1u << 8,
    kGroupRightRing = 1u << 9,
    kGroupRightPinky = 1u << 10,
    kGroupLeftHand = kGroupLeftThumb | kGroupLeftIndex | kGroupLeftMiddle | kGroupLeftRing | kGroupLeftPinky,
    kGroupRightHand =
        kGroupRightThumb | kGroupRightIndex | kGroupRightMiddle | kGroupRightRing | kGroupRightPinky,
    kGroupAll = kGroupBody | kGroupLeftHand | kGroupRightHand,
};

// The group of one source bone (same for both skeleton kinds: the finger indices are shared).
BoneGroup bone_group(int source_bone);

// The left/right counterpart of a source bone (itself for the centre line).
int mirror_bone(SkeletonKind kind, int source_bone);

} // namespace axis
