#include "bone_mapping.h"

namespace axis {

bool BoneMapping::set(int source_bone, std::string_view target_name, const TargetSkeleton& skeleton) {
    if (source_bone < 0 || source_bone >= kBoneCount) {
        return false;
    }
    int t = skeleton.find(target_name);
    target[size_t(source_bone)] = t;
    return t >= 0;
}

int BoneMapping::source_of(int target_bone) const {
    for (int i = 0; i < kBoneCount; ++i) {
        if (target[size_t(i)] == target_bone && target_bone >= 0) {
            return i;
        }
    }
    return -1;
}

int BoneMapping::mapped_count() const {
    int n = 0;
    for (int t : target) {
        n += t >= 0;
    }
    return n;
}

} // namespace axis
