// compose_chain() is the one FK of the core: the source pose, the simulator's pose and the target
// rig all go through it. Checked against an independent FK written with 4x4 matrices, and the three
// callers against each other on the same random pose.
#include "core/retarget/forward_kinematics.h"
#include "core/retarget/source_pose.h"
#include "core/retarget/target_skeleton.h"
#include "core/sim/skeleton_pose.h"
#include "retarget/retarget_test_util.h"

#include <doctest/doctest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <random>
#include <vector>

using namespace axis;

namespace {

glm::mat4 matrix(const BoneTransform& t) {
    return glm::translate(glm::mat4(1), t.position) * glm::mat4_cast(t.rotation) *
           glm::scale(glm::mat4(1), t.scale);
}

// Parent-first by recursion up the chain, with matrices: shares no code with compose_chain().
glm::mat4 global_matrix(const std::vector<int>& parents, const std::vector<BoneTransform>& local, int j) {
    return parents[size_t(j)] < 0
               ? matrix(local[size_t(j)])
               : global_matrix(parents, local, parents[size_t(j)]) * matrix(local[size_t(j)]);
}

} // namespace

TEST_CASE("compose_chain: a rig whose parents come after their children, with uniform scales") {
    // 0 <- 2 <- 1 <- 3, and 4 a second root: processing_order() puts 2 before 1.
    TargetSkeleton t;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1, 1);
    const int parents[] = {-1, 2, 0, 1, -1};
    for (int i = 0; i < 5; ++i) {
        BoneTransform rest;
        rest.rotation = test::random_rotation(rng);
        rest.position = glm::vec3(u(rng), u(rng), u(rng));
        rest.scale = glm::vec3(1.5f + 0.25f * float(i));
        t.add_bone("b" + std::to_string(i), parents[i], rest);
    }
    const TargetPose pose = test::rest_pose(t);
    for (int j = 0; j < t.size(); ++j) {
        CAPTURE(j);
        const glm::mat4 m = global_matrix(t.parents, t.rests, j);
        const glm::vec3 origin(m[3]);
        CHECK(glm::length(origin - pose.global[size_t(j)].position) < 1e-4f);
        const glm::vec3 x_axis(m[0]);
        const glm::vec3 got =
            pose.global[size_t(j)].rotation * (pose.global[size_t(j)].scale * glm::vec3(1, 0, 0));
        CHECK(glm::length(x_axis - got) < 1e-4f);
    }
}

TEST_CASE("the source pose, the simulator's pose and the target rig share one FK") {
    std::mt19937 rng(11);
    for (SkeletonKind kind : {SkeletonKind::AxisStudio, SkeletonKind::AxisNeuron}) {
        CAPTURE(int(kind));
        const BoneTable& table = bone_table(kind);
        const SourceSkeleton skeleton = SourceSkeleton::standard(kind);
        SourcePose source;
        SkeletonPose sim;
        TargetSkeleton rig;
        for (int b = 0; b < kBoneCount; ++b) {
            const glm::quat q = test::random_rotation(rng);
            source.local_rotation[size_t(b)] = q;
            source.local_position[size_t(b)] = skeleton.rest_offsets[size_t(b)];
            sim.rotation[size_t(b)] = q;
            sim.offset[size_t(b)] = skeleton.rest_offsets[size_t(b)];
            BoneTransform rest;
            rest.rotation = q;
            rest.position = skeleton.rest_offsets[size_t(b)];
            rig.add_bone(std::string(table.names[size_t(b)]), table.parents[size_t(b)], rest);
        }
        forward_kinematics(skeleton, source);
        std::array<glm::quat, kBoneCount> rot;
        std::array<glm::vec3, kBoneCount> pos;
        sim.global(table, rot, pos);
        const TargetPose target = test::rest_pose(rig);
        for (int b = 0; b < kBoneCount; ++b) {
            CAPTURE(b);
            const glm::mat4 m = global_matrix(rig.parents, rig.rests, b);
            CHECK(glm::length(glm::vec3(m[3]) - source.global_position[size_t(b)]) < 1e-5f);
            CHECK(test::angle_deg(glm::quat_cast(glm::mat3(m)), source.global_rotation[size_t(b)]) < 1e-2f);
            // Scale 1 throughout: the three stores give the same floats.
            CHECK(source.global_rotation[size_t(b)] == rot[size_t(b)]);
            CHECK(source.global_position[size_t(b)] == pos[size_t(b)]);
            CHECK(target.global[size_t(b)].rotation == rot[size_t(b)]);
            CHECK(target.global[size_t(b)].position == pos[size_t(b)]);
            CHECK(target.global[size_t(b)].scale == glm::vec3(1));
        }
    }
}
