// The one Axis -> Godot conversion, proven with a known pose on real frame values.
#include "core/retarget/axis_space.h"
#include "core/retarget/source_pose.h"
#include "retarget/retarget_test_util.h"

#include <doctest/doctest.h>

using namespace axis;

namespace {

// A 180-value frame (no displacement): Hips position, then Y X Z degrees per joint.
BvhFrame tpose_frame(const SourceSkeleton& s) {
    BvhFrame f;
    f.data_count = 180;
    f.with_disp = false;
    f.values.fill(0);
    f.values[1] = s.rest_offsets[0].y * 100.0f;
    return f;
}

void set_euler(BvhFrame& f, int bone, glm::vec3 yxz) {
    int at = f.value_offset(bone) + (f.has_position(bone) ? 3 : 0);
    f.values[size_t(at)] = yxz.x;
    f.values[size_t(at + 1)] = yxz.y;
    f.values[size_t(at + 2)] = yxz.z;
}

} // namespace

TEST_CASE("axis space: the T-pose puts the left side at +X, forward at +Z, metres") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    BvhFrame f = tpose_frame(s);
    SourcePose p;
    pose_from_frame(s, f, p);
    const int lhand = find_bone(s.kind, "LeftHand"), rhand = find_bone(s.kind, "RightHand");
    const int lfoot = find_bone(s.kind, "LeftFoot"), head = find_bone(s.kind, "Head");
    CHECK(p.global_position[0].y == doctest::Approx(0.9143).epsilon(1e-4)); // PNS template, cm -> m
    CHECK(p.global_position[size_t(lhand)].x > 0.5f);
    CHECK(p.global_position[size_t(rhand)].x < -0.5f);
    CHECK(p.global_position[size_t(lfoot)].x > 0.05f);
    CHECK(p.global_position[size_t(lfoot)].y < 0.15f);
    CHECK(p.global_position[size_t(head)].y > 1.4f);
}

TEST_CASE("axis space: a raised left arm (Z rotation +90 in the YXZ channels) ends at +X, +Y") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    BvhFrame f = tpose_frame(s);
    const int larm = find_bone(s.kind, "LeftArm"), lhand = find_bone(s.kind, "LeftHand");
    const int head = find_bone(s.kind, "Head");
    set_euler(f, larm, {0, 0, 90});
    SourcePose p;
    pose_from_frame(s, f, p);
    glm::vec3 shoulder = p.global_position[size_t(larm)];
    glm::vec3 hand = p.global_position[size_t(lhand)];
    CHECK(shoulder.x > 0.1f);
    CHECK(hand.x == doctest::Approx(shoulder.x).epsilon(1e-3));
    CHECK(hand.y > p.global_position[size_t(head)].y);
    CHECK(std::fabs(hand.z) < 1e-4f);
    // Facing: turning the Hips +90 degrees about Y (left turn seen from above) moves the left hand to -Z.
    BvhFrame g = tpose_frame(s);
    set_euler(g, 0, {90, 0, 0});
    pose_from_frame(s, g, p);
    CHECK(p.global_position[size_t(lhand)].z < -0.5f);
    CHECK(std::fabs(p.global_position[size_t(lhand)].x) < 1e-3f);
}

TEST_CASE("axis space: stream displacement replaces the template offsets") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    BvhFrame f;
    f.data_count = 354;
    f.with_disp = true;
    f.values.fill(0);
    for (int b = 0; b < kBoneCount; ++b) {
        glm::vec3 o = s.rest_offsets[size_t(b)] * 100.0f * 1.1f; // a taller performer
        f.values[size_t(6 * b)] = o.x;
        f.values[size_t(6 * b + 1)] = o.y;
        f.values[size_t(6 * b + 2)] = o.z;
    }
    SourcePose p, q;
    pose_from_frame(s, f, p, OffsetSource::Stream);
    pose_from_frame(s, f, q, OffsetSource::Skeleton);
    const int head = find_bone(s.kind, "Head");
    SourcePose r = SourcePose::rest(s);
    float rest_h = r.global_position[size_t(head)].y;
    CHECK(p.global_position[size_t(head)].y == doctest::Approx(rest_h * 1.1f).epsilon(1e-4));
    // Skeleton offsets: only the Hips height comes from the frame.
    CHECK(q.global_position[size_t(head)].y - q.global_position[0].y ==
          doctest::Approx(rest_h - r.global_position[0].y).epsilon(1e-4));
}

TEST_CASE("axis space: a reference node (186 values) is the parent of Hips") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    BvhFrame f;
    f.data_count = 186;
    f.with_disp = false;
    f.with_ref = true;
    f.values.fill(0);
    // Reference: 1 m along +X, turned 90 degrees about Y (channels Y X Z).
    f.values[0] = 100;
    f.values[3] = 90;
    // Hips 0.9 m up and 0.5 m forward of the reference.
    f.values[6 + 1] = 90;
    f.values[6 + 2] = 50;
    REQUIRE(f.joint_count() == kBoneCount);
    SourcePose p;
    pose_from_frame(s, f, p);
    CHECK(p.global_position[0].x == doctest::Approx(1.5f));
    CHECK(p.global_position[0].y == doctest::Approx(0.9f));
    CHECK(std::fabs(p.global_position[0].z) < 1e-5f);
    CHECK(axis::test::angle_deg(p.global_rotation[0],
                                glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0))) < 1e-3f);
}
