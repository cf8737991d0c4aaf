// The one BVH exporter (core/record/bvh_export.h) and what it is built on: the frame ordering
// rule (FrameSequence), the period fit (StreamPeriodFit) and the streaming writer
// (BvhMotionWriter).
#include "core/io/bvh_motion_writer.h"
#include "core/record/bvh_export.h"
#include "core/record/take_recorder.h"
#include "core/retarget/axis_space.h"
#include "retarget/retarget_test_util.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

using namespace axis;

namespace {

// A source pose at rest except the Hips: yaw `yaw` degrees about Y, and height `height` cm.
struct YawPose {
    std::array<glm::quat, kBoneCount> rotations;
    std::array<glm::vec3, kBoneCount> positions;
    YawPose(const SourceSkeleton& s, float yaw, float height = 90) {
        rotations.fill(glm::quat(1, 0, 0, 0));
        positions = s.rest_offsets;
        rotations[0] = euler_to_quat(glm::vec3(yaw, 0, 0), s.order);
        positions[0] = axis_to_godot_position(glm::vec3(0, height, 0));
    }
};

struct Exported {
    BvhFile file;
    BvhExportReport report;
};

// Frames (frame_index, receive time, yaw) through the exporter, read back with parse_bvh.
Exported export_frames(const std::vector<std::tuple<uint32_t, double, float>>& frames,
                       double frame_time = 0) {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    BvhStringOutput out;
    BvhExport bvh;
    REQUIRE(bvh.begin(out, source_bvh_hierarchy(s), s.order));
    for (const auto& [index, time, yaw] : frames) {
        YawPose pose(s, yaw);
        REQUIRE(bvh.add(index, time, pose.rotations.data(), pose.positions.data()));
    }
    REQUIRE(bvh.finish(frame_time, 1.0 / 60));
    Exported e;
    std::string error;
    REQUIRE_MESSAGE(parse_bvh(out.text, e.file, &error), error);
    e.report = bvh.report();
    return e;
}

float hips_yaw(const BvhFile& f, int frame) {
    return f.frame(frame)[3]; // Xposition Yposition Zposition Yrotation Xrotation Zrotation
}

} // namespace

TEST_CASE("bvh export: the frame sequence rule (next, gap up to the bound, repeat, break, wrap)") {
    FrameSequence seq;
    CHECK(seq.step(10) == FrameStep::First);
    CHECK(seq.step(11) == FrameStep::Next);
    CHECK(seq.missing() == 0);
    CHECK(seq.step(11) == FrameStep::Repeat);
    CHECK(seq.step(13) == FrameStep::Next);
    CHECK(seq.missing() == 1);
    CHECK(seq.step(14 + kMaxFilledFrames) == FrameStep::Next);
    CHECK(seq.missing() == kMaxFilledFrames);
    CHECK(seq.step(14 + kMaxFilledFrames + kMaxFilledFrames + 2) == FrameStep::Break); // one past it
    CHECK(seq.previous() == 14 + kMaxFilledFrames);
    CHECK(seq.step(0) == FrameStep::Break); // back: a new session
    CHECK(seq.step(0xFFFFFFFFu) == FrameStep::Break);
    CHECK(seq.step(0) == FrameStep::Next); // the u32 counter wrapped
    CHECK(seq.missing() == 0);
}

TEST_CASE("bvh export: the period fit averages bursts, pools sessions, and gives 0 without two times") {
    StreamPeriodFit fit;
    CHECK(fit.period() == 0);
    for (int i = 0; i < 400; ++i) {
        fit.add(i, (i / 4 + 1) * 4 / 120.0); // 4 frames per read, stamped with the read's time
    }
    CHECK(fit.period() == doctest::Approx(1 / 120.0).epsilon(0.01));
    fit.new_session(); // 10 s later, a new session counting from 0 again
    for (int i = 0; i < 400; ++i) {
        fit.add(i, 1000 + i / 120.0);
    }
    CHECK(fit.period() == doctest::Approx(1 / 120.0).epsilon(0.01));
    StreamPeriodFit one_chunk;
    for (int i = 0; i < 100; ++i) {
        one_chunk.add(i, 5.0);
    }
    CHECK(one_chunk.period() == 0);
}

TEST_CASE(
    "bvh export: every frame of a shared receive time is a row, in frame_index order, timed by the fit") {
    std::vector<std::tuple<uint32_t, double, float>> frames;
    for (uint32_t i = 0; i < 200; ++i) {
        frames.emplace_back(700 + i, (i / 4 + 1) * 4 / 90.0, float(i)); // 4 frames per chunk
    }
    const Exported e = export_frames(frames);
    REQUIRE(e.file.frame_count == 200);
    for (int f = 0; f < 200; ++f) {
        CHECK(hips_yaw(e.file, f) == doctest::Approx(f).epsilon(1e-4));
    }
    CHECK(e.file.frame_time == doctest::Approx(1 / 90.0).epsilon(0.01));
    CHECK(e.report.frames == 200);
    CHECK(e.report.filled == 0);
    CHECK(e.report.frame_time_source == BvhExportReport::FrameTime::Fitted);
    CHECK(e.report.describe() == "200 frames (0 missing filled)");
    // One chunk: no rate in the times, so the fallback.
    const Exported one = export_frames({{0, 3.0, 0.f}, {1, 3.0, 1.f}, {2, 3.0, 2.f}});
    CHECK(one.file.frame_count == 3);
    CHECK(one.report.frame_time_source == BvhExportReport::FrameTime::Fallback);
    CHECK(one.file.frame_time == doctest::Approx(1 / 60.0));
}

TEST_CASE("bvh export: gaps are filled up to the bound, breaks start a segment, repeats are counted") {
    const uint32_t far = 5 + kMaxFilledFrames + 1 + 1;
    const Exported e = export_frames({{1000, NAN, 0.f},
                                      {1001, NAN, 1.f},
                                      {1004, NAN, 4.f},  // 2 missing: filled with frame 1001's pose
                                      {1004, NAN, 99.f}, // repeated: skipped
                                      {0, NAN, 10.f},    // a new session
                                      {1, NAN, 11.f},
                                      {far, NAN, 12.f}}, // a jump past the bound
                                     1 / 120.0);
    const float expected[] = {0, 1, 1, 1, 4, 10, 11, 12};
    REQUIRE(e.file.frame_count == 8);
    for (int f = 0; f < 8; ++f) {
        CHECK(hips_yaw(e.file, f) == doctest::Approx(expected[f]).epsilon(1e-4));
    }
    CHECK(e.file.frame_time == doctest::Approx(1 / 120.0));
    CHECK(e.report.filled == 2);
    CHECK(e.report.repeated == 1);
    CHECK(e.report.breaks == 2);
    CHECK(e.report.segments() == 3);
    REQUIRE(e.report.listed_breaks.size() == 2);
    CHECK(e.report.listed_breaks[0].frame == 5);
    CHECK(e.report.listed_breaks[0].from == 1004);
    CHECK(e.report.listed_breaks[0].to == 0);
    CHECK(e.report.describe() == "8 frames (2 missing filled), 3 segments (frame_index 1004 -> 0 at frame 5; "
                                 "frame_index 1 -> " +
                                     std::to_string(far) + " at frame 7), 1 repeated frame_index skipped");
}

TEST_CASE("bvh export: a non-finite value is held from the last finite one and does not spread") {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    BvhStringOutput out;
    BvhExport bvh;
    REQUIRE(bvh.begin(out, source_bvh_hierarchy(s), s.order));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (uint32_t i = 0; i < 30; ++i) {
        // A full turn's worth of yaw, so Euler unwrapping matters; frame 10 is NaN, 20 has an inf height.
        YawPose pose(s, float(i) * 25, i == 20 ? INFINITY : 90.f + float(i));
        if (i == 10) {
            pose.rotations[0] = glm::quat(nan, nan, nan, nan);
        }
        REQUIRE(bvh.add(i, NAN, pose.rotations.data(), pose.positions.data()));
    }
    REQUIRE(bvh.finish(1 / 60.0, 1 / 60.0));
    CHECK(out.text.find("nan") == std::string::npos);
    CHECK(out.text.find("inf") == std::string::npos);
    BvhFile f;
    REQUIRE(parse_bvh(out.text, f));
    REQUIRE(f.frame_count == 30);
    for (int i = 0; i < 30; ++i) {
        const float yaw = i == 10 ? 9 * 25.f : float(i) * 25; // continuous: no wrap back
        CHECK(hips_yaw(f, i) == doctest::Approx(yaw).epsilon(1e-4));
        CHECK(f.frame(i)[1] == doctest::Approx(i == 20 ? 90.f + 19 : 90.f + float(i)));
    }
    CHECK(bvh.report().held_values == 4); // 3 angles of the NaN rotation, 1 position component
    CHECK(bvh.report().held_frames == 2);
}

TEST_CASE("bvh export: the streamed file reads back as write_bvh's, and rows allocate nothing") {
    // Joints out of depth-first order: the writer moves their columns as write_bvh does.
    BvhFile f;
    f.joints.resize(3);
    f.joints[0] = BvhJoint{"Root", -1, {0, 1, 0}, axis_joint_channels(true, RotationOrder::ZXY), false, {}};
    f.joints[1] =
        BvhJoint{"Leaf", 2, {0, 2, 0}, axis_joint_channels(false, RotationOrder::ZXY), true, {0, 1, 0}};
    f.joints[2] = BvhJoint{"Mid", 0, {1, 0, 0}, axis_joint_channels(false, RotationOrder::ZXY), false, {}};
    f.frame_time = 1 / 30.0;
    f.frame_count = 2000;
    for (int i = 0; i < f.frame_count * f.channel_count(); ++i) {
        f.motion.push_back(float(i % 977) * 0.37f - 50);
    }
    BvhStringOutput out;
    BvhMotionWriter writer;
    REQUIRE(writer.begin(out, f));
    out.text.reserve(1 << 20);
    test::AllocationScope scope;
    for (int i = 0; i < f.frame_count; ++i) {
        REQUIRE(writer.add_row(f.frame(i)));
    }
    CHECK(scope.count() == 0);
    REQUIRE(writer.finish(f.frame_time));
    BvhFile streamed, whole;
    REQUIRE(parse_bvh(out.text, streamed));
    REQUIRE(parse_bvh(write_bvh(f), whole));
    CHECK(streamed.frame_count == whole.frame_count);
    CHECK(streamed.frame_time == whole.frame_time);
    CHECK(streamed.motion == whole.motion);
    REQUIRE(streamed.joints.size() == whole.joints.size());
    for (size_t j = 0; j < whole.joints.size(); ++j) {
        CHECK(streamed.joints[j].name == whole.joints[j].name);
        CHECK(streamed.joints[j].parent == whole.joints[j].parent);
    }
}

TEST_CASE("bvh export: a recorder take keeps every frame of a shared receive time and exports by the same "
          "rules, on the performer and on the rig") {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const TargetSkeleton t = test::copy_of_source(s);
    TakeRecorder source, rig;
    source.begin_source(s);
    rig.begin_target(t, {0}, {}, true); // keep_frames: for the BVH on the rig
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // Session 1: frames 1000..1099 read 4 at a time (one receive time per read), 1050..1051 lost;
    // then Axis Studio restarts: frames 0..49. Frame 1010's Hips rotation is NaN.
    std::vector<std::pair<uint32_t, float>> sent;
    for (uint32_t i = 1000; i < 1100; ++i) {
        if (i != 1050 && i != 1051) {
            sent.emplace_back(i, float(i - 1000));
        }
    }
    for (uint32_t i = 0; i < 50; ++i) {
        sent.emplace_back(i, float(100 + i));
    }
    TargetPose target;
    target.resize(t.size());
    for (size_t k = 0; k < sent.size(); ++k) {
        YawPose pose(s, sent[k].second);
        if (sent[k].first == 1010) {
            pose.rotations[0] = glm::quat(nan, nan, nan, nan);
        }
        SourcePose sp = SourcePose::rest(s);
        sp.local_rotation = pose.rotations;
        sp.local_position = pose.positions;
        for (int b = 0; b < t.size(); ++b) {
            target.local[size_t(b)].rotation = pose.rotations[size_t(b)];
            target.local[size_t(b)].position = pose.positions[size_t(b)];
        }
        const double time = 10.0 + double(k / 4 + 1) * 4 / 120.0 + (sent[k].first < 1000 ? 5.0 : 0.0);
        REQUIRE(source.add_source_pose(time, sent[k].first, sp));
        REQUIRE(rig.add_target_pose(time, sent[k].first, target));
    }
    CHECK(source.frame_count() == int(sent.size()));
    CHECK(rig.frame_count() == int(sent.size()));
    CHECK(rig.breaks() == 1);
    CHECK(rig.stream_period() == doctest::Approx(1 / 120.0).epsilon(0.02));
    for (TakeRecorder* take : {&source, &rig}) {
        BvhStringOutput out;
        BvhExportReport report;
        std::string error;
        REQUIRE_MESSAGE(take->export_bvh(out, 0, &report, &error), error);
        CHECK(out.text.find("nan") == std::string::npos);
        BvhFile f;
        REQUIRE(parse_bvh(out.text, f));
        REQUIRE(f.frame_count == int(sent.size()) + 2); // the 2 lost frames filled
        CHECK(report.filled == 2);
        CHECK(report.segments() == 2);
        REQUIRE(report.listed_breaks.size() == 1);
        CHECK(report.listed_breaks[0].from == 1099);
        CHECK(report.listed_breaks[0].to == 0);
        CHECK(report.listed_breaks[0].frame == 100);
        CHECK(report.held_values == 3);
        CHECK(f.frame_time == doctest::Approx(1 / 120.0).epsilon(0.02));
        const int yaw_column = f.joints[0].channels.size() == 6 ? 3 : 0;
        int row = 0;
        for (size_t k = 0; k < sent.size(); ++k, ++row) {
            if (sent[k].first == 1052) {
                row += 2; // after the fill
            }
            const float expected = sent[k].first == 1010 ? 9.f : sent[k].second;
            CHECK(f.frame(row)[yaw_column] == doctest::Approx(expected).epsilon(1e-4));
        }
    }
}

TEST_CASE("bvh export: a take whose frames all share one receive time keys them at the fallback period") {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TakeRecorder rec;
    rec.begin_source(s, false, KeyReductionBounds{0, 0});
    for (uint32_t i = 0; i < 3; ++i) {
        REQUIRE(rec.add_source_pose(7.0, 40 + i, SourcePose::rest(s)));
    }
    CHECK(rec.stream_period() == 0);
    const Take take = rec.finish();
    REQUIRE(take.tracks[0].rotation.size() == 3);
    for (size_t k = 0; k < 3; ++k) {
        CHECK(take.tracks[0].rotation[k].time == doctest::Approx(double(k) * kFallbackFramePeriod));
    }
    BvhFile f;
    REQUIRE(rec.to_bvh(f));
    CHECK(f.frame_count == 3);
    CHECK(f.frame_time == doctest::Approx(kFallbackFramePeriod));
}
