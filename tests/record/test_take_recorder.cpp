// Take recorder: tracks from target and source poses, gap detection, reduction, BVH export.
#include "core/record/take_recorder.h"
#include "core/retarget/axis_space.h"
#include "core/retarget/retargeter.h"
#include "retarget/retarget_test_util.h"

#include <doctest/doctest.h>

using namespace axis;
using namespace axis::test;

namespace {

// Every Axis bone onto the target bone of the same name.
bool setup_by_name(Retargeter& rt, const SourceSkeleton& s, const TargetSkeleton& t) {
    BoneMapping m;
    for (int i = 0; i < kBoneCount; ++i) {
        m.set(i, bone_table(s.kind).names[size_t(i)], t);
    }
    return rt.setup(s, t, m);
}

} // namespace

TEST_CASE("take recorder: target poses become per-bone tracks, gaps are reported from frame_index") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TargetSkeleton t = copy_of_source(s);
    Retargeter rt;
    REQUIRE(setup_by_name(rt, s, t));
    TakeRecorder rec;
    rec.begin_target(t, {rt.target_hips()}, KeyReductionBounds{0, 0});
    TakeRecorder reduced_rec; // the same frames with the default bounds
    reduced_rec.begin_target(t, {rt.target_hips()});
    std::mt19937 rng(30);
    TargetPose out;
    out.resize(t.size());
    const uint32_t indices[] = {100, 101, 102, 105, 106, 106, 107, 110};
    std::vector<TargetPose> kept;
    int k = 0;
    for (uint32_t idx : indices) {
        SourcePose p = random_pose(s, rng);
        rt.retarget(p, out);
        bool added = rec.add_target_pose(1000.0 + (idx - 100) / 60.0, idx, out);
        CHECK(added == (k != 5)); // the repeated 106 is dropped
        CHECK(reduced_rec.add_target_pose(1000.0 + (idx - 100) / 60.0, idx, out) == added);
        if (added) {
            kept.push_back(out);
        }
        ++k;
    }
    CHECK(rec.frame_count() == 7);
    REQUIRE(rec.gaps().size() == 2);
    CHECK(rec.gaps()[0].last_index == 102);
    CHECK(rec.gaps()[0].next_index == 105);
    CHECK(rec.gaps()[0].missing() == 2);
    CHECK(rec.gaps()[0].time == doctest::Approx(5 / 60.0));
    CHECK(rec.gaps()[1].missing() == 2);
    Take take = rec.finish();
    CHECK(take.frame_count == 7);
    CHECK(take.length == doctest::Approx(10 / 60.0));
    REQUIRE(take.tracks.size() == size_t(t.size()));
    CHECK(take.tracks[0].bone == "Hips");
    // 7 frames + one hold key per gap: the pose steps across a gap instead of blending over it.
    CHECK(take.tracks[0].position.size() == 9);
    CHECK(take.tracks[1].position.empty());
    const float frame_times[] = {0, 1 / 60.f, 2 / 60.f, 5 / 60.f, 6 / 60.f, 7 / 60.f, 10 / 60.f};
    for (size_t b = 0; b < take.tracks.size(); ++b) {
        const std::vector<RotationKey>& keys = take.tracks[b].rotation;
        REQUIRE(keys.size() == 9);
        for (size_t f = 0; f < kept.size(); ++f) {
            const size_t k = f + (f >= 3) + (f >= 6); // after the 1st and 2nd hold key
            CHECK(keys[k].value == kept[f].local[b].rotation);
            CHECK(keys[k].time == doctest::Approx(frame_times[f]));
        }
        CHECK(keys[3].value == kept[2].local[b].rotation); // holds frame 102...
        CHECK(keys[3].time == doctest::Approx(5 / 60.0 - TakeRecorder::kHoldSeconds));
        CHECK(keys[7].value == kept[5].local[b].rotation); // ...and frame 107
        // Half-way through the gap the take still shows the frame before it.
        CHECK(rotation_angle_degrees(sample_track(keys, 3.5f / 60), kept[2].local[b].rotation) < 1e-3f);
    }
    // Reduced with the default bound, every key stays within it.
    Take reduced = reduced_rec.finish();
    for (size_t b = 0; b < reduced.tracks.size(); ++b) {
        CHECK(reduced.tracks[b].rotation.size() >= 3 * 2 + 2); // each segment keeps its ends + holds
        for (const RotationKey& key : take.tracks[b].rotation) {
            CHECK(rotation_angle_degrees(sample_track(reduced.tracks[b].rotation, key.time), key.value) <=
                  0.1001f);
        }
    }
}

TEST_CASE(
    "take recorder: a source take writes a BVH on the source skeleton that reads back as the same motion") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TakeRecorder rec;
    rec.begin_source(s);
    std::mt19937 rng(31);
    std::vector<SourcePose> poses;
    for (int i = 0; i < 30; ++i) {
        poses.push_back(random_pose(s, rng, 80));
        REQUIRE(rec.add_source_pose(i / 90.0, uint32_t(i), poses.back()));
    }
    Take take = rec.finish();
    CHECK(take.tracks[size_t(find_bone(s.kind, "Neck1"))].bone == "Neck1");
    CHECK(take.tracks[0].position.size() >= 2);
    BvhFile bvh;
    std::string err;
    REQUIRE_MESSAGE(rec.to_bvh(bvh, 0, &err), err);
    CHECK(bvh.frame_count == 30);
    CHECK(bvh.frame_time == doctest::Approx(1 / 90.0));
    CHECK(bvh.channel_count() == 354);
    BvhFile back;
    REQUIRE_MESSAGE(parse_bvh(write_bvh(bvh), back, &err), err);
    SourceSkeleton s2 = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    REQUIRE_MESSAGE(s2.set_from_bvh(back, &err), err);
    float max_rot = 0, max_pos = 0;
    for (int i = 0; i < 30; ++i) {
        SourcePose p;
        REQUIRE(pose_from_bvh_row(s2, back, i, p));
        for (int b = 0; b < kBoneCount; ++b) {
            max_rot = std::max(
                max_rot, angle_deg(p.local_rotation[size_t(b)], poses[size_t(i)].local_rotation[size_t(b)]));
            max_pos = std::max(max_pos, glm::length(p.global_position[size_t(b)] -
                                                    poses[size_t(i)].global_position[size_t(b)]));
        }
    }
    MESSAGE("source take -> BVH -> pose: max rotation error " << max_rot << " deg, position " << max_pos
                                                              << " m");
    CHECK(max_rot < 0.01f);
    CHECK(max_pos < 1e-4f);
    TakeRecorder target_rec;
    TargetSkeleton t = copy_of_source(s);
    target_rec.begin_target(t);
    CHECK_FALSE(target_rec.to_bvh(bvh, 0, &err)); // nothing recorded
}

TEST_CASE("take recorder: a target take writes a BVH on the rig that reads back as the same local poses") {
    // A rig with rotated rests (not the Axis skeleton): BVH rotations are its local pose rotations.
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    std::mt19937 rng(32);
    std::array<glm::quat, kBoneCount> rests;
    for (auto& r : rests) {
        r = random_pose(s, rng, 60).local_rotation[3];
    }
    TargetSkeleton t = copy_of_source(s, &rests);
    Retargeter rt;
    REQUIRE(setup_by_name(rt, s, t));
    TakeRecorder rec;
    rec.begin_target(t, {rt.target_hips()}, {}, true); // keeps its frames for BVH
    std::vector<TargetPose> poses;
    TargetPose out;
    out.resize(t.size());
    for (int i = 0; i < 24; ++i) {
        rt.retarget(random_pose(s, rng, 80), out);
        poses.push_back(out);
        REQUIRE(rec.add_target_pose(i / 120.0, uint32_t(i), out));
    }
    BvhFile bvh;
    std::string err;
    REQUIRE_MESSAGE(rec.to_bvh(bvh, 0, &err), err);
    CHECK(bvh.frame_time == doctest::Approx(1 / 120.0));
    BvhFile back;
    REQUIRE_MESSAGE(parse_bvh(write_bvh(bvh), back, &err), err);
    REQUIRE(back.joints.size() == size_t(t.size()));
    CHECK(back.joints[0].channels.size() == 6); // the root (Hips) carries its position
    CHECK(back.joints[1].channels.size() == 3);
    float max_rot = 0, max_pos = 0;
    for (int f = 0; f < back.frame_count; ++f) {
        const float* row = back.frame(f);
        int col = 0;
        for (size_t j = 0; j < back.joints.size(); ++j) {
            const int b = t.find(back.joints[j].name);
            REQUIRE(b >= 0);
            if (back.joints[j].channels.size() == 6) {
                const glm::vec3 p = axis_to_godot_position(glm::vec3(row[col], row[col + 1], row[col + 2]));
                max_pos = std::max(max_pos, glm::length(p - poses[size_t(f)].local[size_t(b)].position));
                col += 3;
            }
            const glm::quat q =
                euler_to_quat(glm::vec3(row[col], row[col + 1], row[col + 2]), kDefaultRotationOrder);
            max_rot = std::max(max_rot, angle_deg(q, poses[size_t(f)].local[size_t(b)].rotation));
            col += 3;
        }
    }
    MESSAGE("target take -> BVH -> pose: max rotation error " << max_rot << " deg, position " << max_pos
                                                              << " m");
    CHECK(max_rot < 0.01f);
    CHECK(max_pos < 1e-4f);
}

TEST_CASE("take recorder: BVH Euler curves stay continuous through a full turn") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TakeRecorder rec;
    rec.begin_source(s);
    const int n = 240;
    std::vector<SourcePose> poses;
    for (int i = 0; i < n; ++i) {
        SourcePose p = SourcePose::rest(s);
        float a = glm::radians(720.0f * float(i) / float(n)); // two full turns of the Hips about Y
        p.local_rotation[0] =
            glm::angleAxis(a, glm::vec3(0, 1, 0)) * glm::angleAxis(0.3f, glm::vec3(1, 0, 0));
        // A forearm bending through X = 90 degrees, where YXZ's asin branch flips to the twin triple,
        // and an upper arm moving on two axes away from the gimbal.
        p.local_rotation[15] =
            glm::angleAxis(glm::radians(90.0f + 12.0f * std::sin(float(i) * 0.1f)), glm::vec3(1, 0, 0));
        p.local_rotation[14] =
            glm::angleAxis(glm::radians(50.0f + 10.0f * std::sin(float(i) * 0.1f)), glm::vec3(1, 0, 0)) *
            glm::angleAxis(0.2f, glm::vec3(0, 0, 1));
        forward_kinematics(s, p);
        poses.push_back(p);
        REQUIRE(rec.add_source_pose(i / 60.0, uint32_t(i), p));
    }
    BvhFile bvh;
    REQUIRE(rec.to_bvh(bvh));
    float max_jump = 0;
    for (int f = 1; f < n; ++f) {
        for (int c = 0; c < bvh.channel_count(); ++c) {
            max_jump = std::max(max_jump, std::fabs(bvh.frame(f)[c] - bvh.frame(f - 1)[c]));
        }
        for (int b : {0, 14, 15}) {
            const float* e = bvh.frame(f) + 6 * b + 3;
            CHECK(angle_deg(euler_to_quat({e[0], e[1], e[2]}, s.order),
                            poses[size_t(f)].local_rotation[size_t(b)]) < 0.01f);
        }
    }
    MESSAGE("largest per-frame change of any BVH channel: " << max_jump << " deg");
    CHECK(max_jump < 10.0f);             // 3 degrees of yaw per frame, plus the swing
    CHECK(bvh.frame(n - 1)[3] > 600.0f); // the Hips Y channel kept counting past 360
}

TEST_CASE("take recorder: keys sit on the stream clock even when frames arrive in bursts") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TakeRecorder rec;
    rec.begin_source(s, false, KeyReductionBounds{0, 0});
    const SourcePose rest = SourcePose::rest(s);
    // 240 Hz frames read four at a time, 2 us apart, every 1/60 s; frames 50..52 lost.
    int added = 0;
    for (uint32_t i = 0; i < 120; ++i) {
        if (i >= 50 && i <= 52) {
            continue;
        }
        const double arrival = 100.0 + (i / 4 + 1) / 60.0 + (i % 4) * 2e-6;
        added += rec.add_source_pose(arrival, 7000 + i, rest);
    }
    REQUIRE(added == 117);
    CHECK(rec.stream_period() == doctest::Approx(1 / 240.0).epsilon(0.02));
    const Take take = rec.finish();
    const std::vector<RotationKey>& keys = take.tracks[0].rotation;
    REQUIRE(keys.size() == 117 + 1); // + the hold key of the gap
    float smallest = 1, largest = 0;
    for (size_t k = 1; k < keys.size(); ++k) {
        const float step = keys[k].time - keys[k - 1].time;
        if (step > TakeRecorder::kHoldSeconds * 2) {
            smallest = std::min(smallest, step);
            largest = std::max(largest, step);
        }
    }
    CHECK(smallest > 0.9f / 240);        // no bunched keys...
    CHECK(largest < 4.1f * 1.02f / 240); // ...and the gap spans its 4 frame periods
    REQUIRE(take.gaps.size() == 1);
    CHECK(take.gaps[0].time == doctest::Approx(53 * rec.stream_period()).epsilon(0.001));
}
