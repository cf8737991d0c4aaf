#include "target_skeleton.h"

#include "forward_kinematics.h"

namespace axis {

int TargetSkeleton::add_bone(std::string name, int parent, const BoneTransform& rest) {
    names.push_back(std::move(name));
    parents.push_back(parent);
    rests.push_back(rest);
    return int(names.size()) - 1;
}

int TargetSkeleton::find(std::string_view name) const {
    for (size_t i = 0; i < names.size(); ++i) {
        if (names[i] == name) {
            return int(i);
        }
    }
    return -1;
}

bool TargetSkeleton::processing_order(std::vector<int>& order, std::string* error) const {
    const int n = size();
    order.clear();
    if (int(parents.size()) != n || int(rests.size()) != n) {
        if (error) {
            *error = "target skeleton: names, parents and rests differ in length";
        }
        return false;
    }
    std::vector<std::vector<int>> children(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        int p = parents[size_t(i)];
        if (p >= n || p < -1 || p == i) {
            if (error) {
                *error = "target skeleton: bone " + names[size_t(i)] + " has an invalid parent";
            }
            return false;
        }
        if (p >= 0) {
            children[size_t(p)].push_back(i);
        }
    }
    order.reserve(size_t(n));
    for (int i = 0; i < n; ++i) {
        if (parents[size_t(i)] < 0) {
            order.push_back(i);
        }
    }
    for (size_t k = 0; k < order.size(); ++k) {
        for (int c : children[size_t(order[k])]) {
            order.push_back(c);
        }
    }
    if (int(order.size()) != n) {
        order.clear();
        if (error) {
            *error = "target skeleton: the parents form a cycle";
        }
        return false;
    }
    return true;
}

void TargetPose::resize(int bone_count) {
    local.resize(size_t(bone_count));
    global.resize(size_t(bone_count));
}

void forward_kinematics(const TargetSkeleton& skeleton, const std::vector<int>& order, TargetPose& pose) {
    compose_chain(order, skeleton.parents, PackedTransforms<const BoneTransform>{pose.local.data()},
                  PackedTransforms<BoneTransform>{pose.global.data()});
}

} // namespace axis
