#include "skeleton_pose.h"

namespace axis {

void SkeletonPose::global(const BoneTable& table, std::array<glm::quat, kBoneCount>& rot,
                          std::array<glm::vec3, kBoneCount>& pos) const {
    for (int i = 0; i < kBoneCount; ++i) {
        int p = table.parents[size_t(i)];
        if (p < 0) {
            rot[size_t(i)] = rotation[size_t(i)];
            pos[size_t(i)] = offset[size_t(i)];
        } else {
            rot[size_t(i)] = rot[size_t(p)] * rotation[size_t(i)];
            pos[size_t(i)] = pos[size_t(p)] + rot[size_t(p)] * offset[size_t(i)];
        }
    }
}

} // namespace axis
