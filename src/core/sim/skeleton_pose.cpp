#include "skeleton_pose.h"

#include "core/retarget/forward_kinematics.h"

namespace axis {

void SkeletonPose::global(const BoneTable& table, std::array<glm::quat, kBoneCount>& rot,
                          std::array<glm::vec3, kBoneCount>& pos) const {
    compose_chain(IndexOrder{kBoneCount}, table.parents,
                  SplitTransforms<const glm::quat, const glm::vec3>{rotation.data(), offset.data()},
                  SplitTransforms<glm::quat, glm::vec3>{rot.data(), pos.data()});
}

} // namespace axis
