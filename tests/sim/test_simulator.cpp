// The simulator's motion must be recognisable and its bytes must encode exactly what it says.
#include "core/io/bvh_file.h"
#include "core/io/capture_file.h"
#include "core/protocol/decoder.h"
#include "core/protocol/encoder.h"
#include "core/protocol/framer.h"
#include "core/sim/procedural_motion.h"
#include "core/sim/simulator.h"
#include "support/shared_data.h"

#include <cmath>
#include <cstdio>
#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <unistd.h>

using namespace axis;

namespace {

struct World {
    std::array<glm::quat, kBoneCount> rot;
    std::array<glm::vec3, kBoneCount> pos;
};

World world_at(double t) {
    SkeletonPose p;
    procedural_walk(t, 0, p);
    World w;
    p.global(bone_table(SkeletonKind::AxisStudio), w.rot, w.pos);
    return w;
}

int bone(const char* name) {
    return find_bone(SkeletonKind::AxisStudio, name);
}

std::string temp_path(const char* name) {
    return "/tmp/axis_net_test_" + std::to_string(::getpid()) + "_" + name;
}

} // namespace

TEST_CASE("procedural walk: hips travel forward, limbs swing in opposition, joints bend the right way") {
    const int hips = 0, r_foot = bone("RightFoot"), l_foot = bone("LeftFoot"), r_hand = bone("RightHand"),
              l_hand = bone("LeftHand"), r_knee = bone("RightLeg"), r_hip = bone("RightUpLeg"),
              r_arm = bone("RightArm"), l_arm = bone("LeftArm"), r_elbow = bone("RightForeArm");
    REQUIRE(r_foot > 0);
    int opposite_phases = 0, samples = 0, knee_forward = 0, knee_samples = 0;
    for (int i = 0; i < 44; ++i) {
        const double t = i * 0.025; // one gait cycle (1.1 s)
        World a = world_at(t), b = world_at(t + 0.01);
        const glm::vec3 forward = a.rot[hips] * glm::vec3(0, 0, 1);
        const glm::vec3 left = a.rot[hips] * glm::vec3(1, 0, 0);
        // Hips move the way the character faces (+Z is forward in Axis space).
        glm::vec3 v = b.pos[hips] - a.pos[hips];
        v.y = 0;
        CHECK(glm::dot(glm::normalize(v), glm::normalize(glm::vec3(forward.x, 0, forward.z))) > 0.95f);
        // +X is the character's left.
        CHECK(glm::dot(a.pos[l_hand] - a.pos[r_hand], left) > 50);
        CHECK(glm::dot(a.pos[l_foot] - a.pos[r_foot], left) > 5);
        // Arms hang down from the shoulders, below shoulder height.
        CHECK(a.pos[r_hand].y < a.pos[r_arm].y - 30);
        CHECK(a.pos[l_hand].y < a.pos[l_arm].y - 30);
        // The right hand swings forward while the right foot is behind, and vice versa.
        float right_foot = glm::dot(a.pos[r_foot] - a.pos[hips], forward);
        float left_foot = glm::dot(a.pos[l_foot] - a.pos[hips], forward);
        float right_hand = glm::dot(a.pos[r_hand] - a.pos[hips], forward);
        if (std::fabs(right_foot - left_foot) > 25) {
            ++samples;
            opposite_phases +=
                (right_foot - left_foot) * (right_hand - glm::dot(a.pos[l_hand] - a.pos[hips], forward)) < 0;
        }
        // A bent knee points forward of the hip-ankle line; the elbow bends the hand forward.
        glm::vec3 mid = 0.5f * (a.pos[r_hip] + a.pos[r_foot]);
        if (glm::length(a.pos[r_foot] - a.pos[r_hip]) < 90) {
            ++knee_samples;
            knee_forward += glm::dot(a.pos[r_knee] - mid, forward) > 0;
        }
        CHECK(glm::dot(a.pos[r_hand] - a.pos[r_elbow], forward) > 0);
    }
    CHECK(samples > 10);
    CHECK(opposite_phases == samples);
    CHECK(knee_samples > 5);
    CHECK(knee_forward == knee_samples);
    // Over 2 s the hips cover about 2.2 m and bob within a few cm.
    World start = world_at(0), end = world_at(2);
    CHECK(glm::length(end.pos[hips] - start.pos[hips]) > 150);
}

TEST_CASE("simulator: every rotation order and layout encodes the same pose") {
    const RotationOrder orders[] = {RotationOrder::XYZ, RotationOrder::XZY, RotationOrder::YXZ,
                                    RotationOrder::YZX, RotationOrder::ZXY, RotationOrder::ZYX};
    SkeletonPose pose;
    procedural_walk(0.3, 1, pose);
    for (RotationOrder order : orders) {
        for (int layout = 0; layout < 4; ++layout) {
            SimulatorConfig c;
            c.avatar_count = 2;
            c.rotation_order = order;
            c.with_disp = layout & 1;
            c.with_ref = layout & 2;
            c.rate_hz = 100;
            Simulator sim;
            REQUIRE(sim.open(c));
            BvhFrame f;
            sim.bvh_frame(1, 30, f); // 0.3 s at 100 Hz
            CHECK(f.data_count == bvh_value_count(kBoneCount, c.with_disp, c.with_ref));
            CHECK(f.frame_index == 30);
            CHECK(f.avatar_name.view() == "chr01");
            float worst = 1;
            for (int b = 0; b < kBoneCount; ++b) {
                worst = std::min(worst, std::fabs(glm::dot(f.rotation(b, order), pose.rotation[size_t(b)])));
                if (f.has_position(b)) {
                    CHECK(glm::length(f.position(b) - pose.offset[size_t(b)]) < 1e-3f);
                }
            }
            CAPTURE(to_string(order));
            CHECK(worst > 0.99999f);
        }
    }
}

TEST_CASE("simulator: next() sends what bvh_frame()/calc_frame() describe, deterministically") {
    const SimPacketKind kinds[] = {SimPacketKind::BvhB, SimPacketKind::BvhA, SimPacketKind::String,
                                   SimPacketKind::Calc};
    for (SimPacketKind kind : kinds) {
        SimulatorConfig c;
        c.kind = kind;
        c.avatar_count = 3;
        c.rate_hz = 90;
        Simulator sim;
        REQUIRE(sim.open(c));
        SimBatch batch;
        Framer framer;
        auto any = std::make_unique<AnyFrame>();
        auto bvh = std::make_unique<BvhFrame>();
        auto calc = std::make_unique<CalcFrame>();
        for (uint64_t tick = 0; tick < 5; ++tick) {
            REQUIRE(sim.next(batch));
            CHECK(batch.due_ns == int64_t(double(tick) / 90 * 1e9));
            REQUIRE(batch.packets.size() == 3);
            framer.feed(batch.bytes.data(), batch.bytes.size());
            RawFrame raw;
            for (int a = 0; a < 3; ++a) {
                REQUIRE(framer.next(raw));
                if (kind != SimPacketKind::String) { // the framer leaves a string frame's CRLF out
                    CHECK(raw.size == batch.packets[size_t(a)].size);
                }
                REQUIRE(decode(raw, *any));
                CHECK(any->avatar_index() == uint32_t(a));
                if (kind == SimPacketKind::Calc) {
                    sim.calc_frame(a, tick, *calc);
                    CHECK(any->calc.frame_index == calc->frame_index);
                    CHECK(any->calc.parts[5].bone_quat == calc->parts[5].bone_quat);
                    CHECK(any->calc.parts[5].accel == calc->parts[5].accel);
                    // Bone quaternions are unit length.
                    CHECK(glm::length(any->calc.parts[12].bone_quat) == doctest::Approx(1).epsilon(1e-5));
                } else {
                    sim.bvh_frame(a, tick, *bvh);
                    for (int i = 0; i < bvh->data_count; ++i) {
                        REQUIRE(any->bvh.values[size_t(i)] == bvh->values[size_t(i)]);
                    }
                }
            }
            CHECK_FALSE(framer.next(raw));
        }
    }
}

TEST_CASE("simulator: a capture source replays its chunks with their timing, and loops") {
    const std::string path = temp_path("sim.axcap");
    {
        CaptureWriter w;
        REQUIRE(w.open(path, CaptureTransport::Tcp));
        const uint8_t a[] = {1, 2, 3}, b[] = {4, 5};
        REQUIRE(w.write(5000, 0, 0, a, sizeof a));
        REQUIRE(w.write(5000 + 8000000, 0x7f000001, 7004, b, sizeof b));
        REQUIRE(w.close());
    }
    SimulatorConfig c;
    c.source = SimSource::Capture;
    c.path = path;
    c.rate_hz = 100;
    Simulator sim;
    std::string error;
    REQUIRE_MESSAGE(sim.open(c, &error), error);
    SimBatch batch;
    REQUIRE(sim.next(batch));
    CHECK(batch.due_ns == 0);
    CHECK(batch.bytes == std::vector<uint8_t>{1, 2, 3});
    REQUIRE(sim.next(batch));
    CHECK(batch.due_ns == 8000000);
    CHECK(batch.source_port == 7004);
    REQUIRE(sim.next(batch)); // looped: one period (10 ms) after the last chunk
    CHECK(batch.due_ns == 18000000);
    CHECK(batch.bytes == std::vector<uint8_t>{1, 2, 3});

    c.loop = false;
    Simulator once;
    REQUIRE(once.open(c));
    CHECK(once.next(batch));
    CHECK(once.next(batch));
    CHECK_FALSE(once.next(batch));
    std::remove(path.c_str());
}

TEST_CASE("simulator: an Axis Neuron BVH file source streams the file's rows" *
          doctest::skip(axis::test::shared_data_absent(
              "simulator: an Axis Neuron BVH file source streams the file's rows"))) {
    const std::string dir = test::shared_data_dir();
    if (dir.empty()) {
        MESSAGE("skipped: ../shared/data not found");
        return;
    }
    BvhFile file;
    std::string error;
    REQUIRE_MESSAGE(read_bvh_file(dir + "axis_neuron_sample_motion.bvh", file, &error), error);
    SimulatorConfig c;
    c.source = SimSource::BvhFile;
    c.path = dir + "axis_neuron_sample_motion.bvh";
    c.rate_hz = 125; // the file's 8 ms frame time: tick n is row n
    Simulator sim;
    REQUIRE_MESSAGE(sim.open(c, &error), error);
    // Sent as Axis Neuron sends it: its version and its skeleton (docs/protocol.md §2.1, §5.2).
    CHECK(sim.skeleton() == SkeletonKind::AxisNeuron);
    for (int row = 0; row < file.frame_count; ++row) {
        BvhFrame f;
        sim.bvh_frame(0, uint64_t(row), f);
        CHECK(f.version == kVersionAxisNeuron);
        CHECK(f.raw50 == 0);
        const float* values = file.frame(row);
        int channel = 0;
        for (size_t j = 0; j < file.joints.size(); ++j) {
            const BvhJoint& joint = file.joints[j];
            int b = find_bone(SkeletonKind::AxisNeuron, joint.name);
            if (b < 0) {
                b = find_bone(SkeletonKind::AxisStudio, joint.name);
            }
            REQUIRE(b >= 0);
            REQUIRE(joint.channels.size() == 6);
            glm::vec3 p(values[channel], values[channel + 1], values[channel + 2]);
            glm::vec3 e(values[channel + 3], values[channel + 4], values[channel + 5]);
            CHECK(f.position(b) == p);
            CHECK(std::fabs(glm::dot(f.rotation(b), euler_to_quat(e, RotationOrder::YXZ))) > 0.99999f);
            channel += 6;
        }
    }
}
