#include "bone_mask.h"

#include <string>

namespace axis {

BoneGroup bone_group(int b) {
    // Finger indices are the same in both skeletons (docs/protocol.md §5.1, §5.2).
    static const BoneGroup right[] = {kGroupRightThumb, kGroupRightIndex, kGroupRightMiddle, kGroupRightRing,
                                      kGroupRightPinky};
    static const BoneGroup left[] = {kGroupLeftThumb, kGroupLeftIndex, kGroupLeftMiddle, kGroupLeftRing,
                                     kGroupLeftPinky};
    if (b >= 17 && b <= 35) {
        return b <= 19 ? right[0] : right[1 + (b - 20) / 4];
    }
    if (b >= 40 && b <= 58) {
        return b <= 42 ? left[0] : left[1 + (b - 43) / 4];
    }
    return kGroupBody;
}

int mirror_bone(SkeletonKind kind, int b) {
    if (b < 0 || b >= kBoneCount) {
        return b;
    }
    std::string name(bone_table(kind).names[size_t(b)]);
    std::string swapped;
    if (name.compare(0, 4, "Left") == 0) {
        swapped = "Right" + name.substr(4);
    } else if (name.compare(0, 5, "Right") == 0) {
        swapped = "Left" + name.substr(5);
    } else {
        return b;
    }
    int m = find_bone(kind, swapped);
    return m >= 0 ? m : b;
}

} // namespace axis
