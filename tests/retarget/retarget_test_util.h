// Helpers shared by the retarget and record tests: skeleton copies, random poses, error measures,
// and the location of ../shared/data.
#pragma once

#include "core/retarget/retargeter.h"

#include "support/shared_data.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <glm/gtc/constants.hpp>
#include <random>
#include <string>
#include <sys/stat.h>

namespace axis::test {

inline float angle_deg(const glm::quat& a, const glm::quat& b) {
    glm::dquat r = glm::inverse(glm::dquat(a)) * glm::dquat(b);
    double v = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
    return float(glm::degrees(2.0 * std::atan2(v, std::fabs(r.w))));
}

inline glm::quat random_rotation(std::mt19937& rng, float max_degrees = 180) {
    std::uniform_real_distribution<float> u(-1, 1);
    glm::vec3 axis;
    do {
        axis = glm::vec3(u(rng), u(rng), u(rng));
    } while (glm::length(axis) < 0.1f || glm::length(axis) > 1);
    float angle = glm::radians(max_degrees) * (0.5f * (u(rng) + 1));
    return glm::angleAxis(angle, glm::normalize(axis));
}

// A target with the source's bones, names and joint positions, and the given rest rotations (local
// to the parent). Joint positions stay those of the source rest, whatever the rotations.
inline TargetSkeleton copy_of_source(const SourceSkeleton& s,
                                     const std::array<glm::quat, kBoneCount>* rests = nullptr) {
    TargetSkeleton t;
    const BoneTable& table = bone_table(s.kind);
    std::array<glm::quat, kBoneCount> global{};
    for (int i = 0; i < kBoneCount; ++i) {
        int p = s.parents[size_t(i)];
        BoneTransform r;
        r.rotation = rests ? (*rests)[size_t(i)] : glm::quat(1, 0, 0, 0);
        glm::quat pg = p < 0 ? glm::quat(1, 0, 0, 0) : global[size_t(p)];
        r.position = glm::inverse(pg) * s.rest_offsets[size_t(i)];
        global[size_t(i)] = pg * r.rotation;
        t.add_bone(std::string(table.names[size_t(i)]), p, r);
    }
    return t;
}

// A random but plausible pose: every local rotation within max_degrees, hips moved a little.
inline SourcePose random_pose(const SourceSkeleton& s, std::mt19937& rng, float max_degrees = 60) {
    SourcePose p = SourcePose::rest(s);
    std::uniform_real_distribution<float> u(-0.3f, 0.3f);
    for (int i = 0; i < kBoneCount; ++i) {
        p.local_rotation[size_t(i)] = random_rotation(rng, max_degrees);
    }
    p.local_position[0] += glm::vec3(u(rng), u(rng) * 0.3f, u(rng));
    forward_kinematics(s, p);
    return p;
}

// The rig's rest pose in skeleton space: forward_kinematics() of its rests.
inline TargetPose rest_pose(const TargetSkeleton& t) {
    std::vector<int> order;
    REQUIRE(t.processing_order(order));
    TargetPose pose;
    pose.resize(t.size());
    pose.local = t.rests;
    forward_kinematics(t, order, pose);
    return pose;
}

// The Axis Studio skeleton under a "Root" bone: the rig shape (Rigify, Unreal) whose retarget in
// UndrivenBones::Given reads the root's pose.
inline TargetSkeleton rig_with_root(const SourceSkeleton& s) {
    TargetSkeleton flat = copy_of_source(s);
    TargetSkeleton t;
    const int root = t.add_bone("Root", -1, BoneTransform{});
    for (int i = 0; i < kBoneCount; ++i) {
        t.add_bone(flat.names[size_t(i)], flat.parents[size_t(i)] < 0 ? root : flat.parents[size_t(i)] + 1,
                   flat.rests[size_t(i)]);
    }
    return t;
}

// Bit for bit: the local poses of two retargets.
inline bool same_local(const TargetPose& a, const TargetPose& b) {
    if (a.local.size() != b.local.size()) {
        return false;
    }
    for (size_t i = 0; i < a.local.size(); ++i) {
        if (a.local[i].rotation != b.local[i].rotation || a.local[i].position != b.local[i].position ||
            a.local[i].scale != b.local[i].scale) {
            return false;
        }
    }
    return true;
}

inline bool file_exists(const std::string& p) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0;
}

} // namespace axis::test
