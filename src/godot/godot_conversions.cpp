#include "godot_conversions.h"

#include "core/retarget/retargeter.h"

#include <algorithm>

namespace axis_godot {

axis::TargetSkeleton target_from_skeleton(const godot::Skeleton3D& skeleton) {
    axis::TargetSkeleton target;
    const int count = skeleton.get_bone_count();
    for (int i = 0; i < count; ++i) {
        target.add_bone(to_std(skeleton.get_bone_name(i)), skeleton.get_bone_parent(i),
                        to_core(skeleton.get_bone_rest(i)));
    }
    return target;
}

void pose_from_skeleton(const godot::Skeleton3D& skeleton, axis::TargetPose& out) {
    const int count = skeleton.get_bone_count();
    out.resize(count);
    for (int i = 0; i < count; ++i) {
        out.local[i].rotation = glm::normalize(to_glm(skeleton.get_bone_pose_rotation(i)));
        out.local[i].position = to_glm(skeleton.get_bone_pose_position(i));
        out.local[i].scale = to_glm(skeleton.get_bone_pose_scale(i));
    }
}

void pose_from_skeleton(const godot::Skeleton3D& skeleton, const std::vector<uint8_t>& reads,
                        axis::TargetPose& out) {
    const int count = std::min(int(reads.size()), int(out.local.size()));
    for (int i = 0; i < count; ++i) {
        const uint8_t read = reads[size_t(i)];
        axis::BoneTransform& local = out.local[size_t(i)];
        if (read & axis::Retargeter::kGivenRotation) {
            local.rotation = glm::normalize(to_glm(skeleton.get_bone_pose_rotation(i)));
        }
        if (read & axis::Retargeter::kGivenPositionScale) {
            local.position = to_glm(skeleton.get_bone_pose_position(i));
            local.scale = to_glm(skeleton.get_bone_pose_scale(i));
        }
    }
}

} // namespace axis_godot
