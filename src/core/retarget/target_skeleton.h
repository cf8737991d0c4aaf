// The skeleton being driven (a Godot Skeleton3D, or any rig): bone names, parents and rests local
// to the parent, exactly as Skeleton3D::get_bone_rest returns them.
#pragma once

#include "bone_transform.h"

#include <string>
#include <string_view>
#include <vector>

namespace axis {

struct TargetSkeleton {
    std::vector<std::string> names;
    std::vector<int> parents; // -1 for a root; a parent may come after its child (Godot allows it)
    std::vector<BoneTransform> rests;

    int add_bone(std::string name, int parent, const BoneTransform& rest);
    int size() const { return int(names.size()); }
    int find(std::string_view name) const;

    // Parents-first processing order. Empty with an error when a parent index is out of range or
    // the parents form a cycle.
    bool processing_order(std::vector<int>& order, std::string* error = nullptr) const;
};

// A pose of the target: per-bone transforms local to the parent (what Skeleton3D::set_bone_pose_*
// takes) and their forward kinematics in skeleton space.
struct TargetPose {
    std::vector<BoneTransform> local;
    std::vector<BoneTransform> global;

    void resize(int bone_count);
};

// global from local, with `order` from TargetSkeleton::processing_order.
void forward_kinematics(const TargetSkeleton& skeleton, const std::vector<int>& order, TargetPose& pose);

} // namespace axis
