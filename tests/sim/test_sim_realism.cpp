// The simulated stream must look like Axis Studio's: Calc accelerations without gravity, derivatives
// that agree with the motion, lost flags on the parts a suit has no sensor on, feet on the floor,
// and BVH and Calc together in one session.
#include "core/protocol/decoder.h"
#include "core/protocol/framer.h"
#include "core/sim/procedural_motion.h"
#include "core/sim/sensor_layout.h"
#include "core/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <memory>
#include <unistd.h>
#include <vector>

using namespace axis;

namespace {

glm::quat quat_xyzw(const glm::vec4& v) {
    return glm::quat(v.w, v.x, v.y, v.z);
}

// Rotation by `gyro` (rad/s, in the rotated frame) for `dt` seconds.
glm::quat integrate(const glm::quat& q, const glm::vec3& gyro, float dt) {
    const float angle = glm::length(gyro) * dt;
    if (angle < 1e-9f) {
        return q;
    }
    return q * glm::angleAxis(angle, glm::normalize(gyro));
}

float median(std::vector<float> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// The simulator's bytes as a receiver decodes them: one batch at a time through a framer.
struct DecodedStream {
    Simulator sim;
    SimBatch batch;
    Framer framer;
    std::unique_ptr<AnyFrame> frame = std::make_unique<AnyFrame>();
    RawFrame raw{};

    // Sends the next batch into the framer; its packet count.
    size_t next_batch() {
        REQUIRE(sim.next(batch));
        framer.feed(batch.bytes.data(), batch.bytes.size());
        return batch.packets.size();
    }
    // Decodes the next frame into `frame`; false when the batch is used up.
    bool next_frame() {
        if (!framer.next(raw)) {
            return false;
        }
        REQUIRE(decode(raw, *frame));
        return true;
    }
};

// A Calc simulator streaming a BVH file with this text, written to a temporary path (removed
// by the caller through `path`).
SimulatorConfig file_calc_config(const char* tag, const std::string& text, std::string& path) {
    path = "/tmp/axis_sim_" + std::string(tag) + "_" + std::to_string(::getpid()) + ".bvh";
    FILE* out = std::fopen(path.c_str(), "w");
    REQUIRE(out);
    REQUIRE(std::fputs(text.c_str(), out) >= 0);
    REQUIRE(std::fclose(out) == 0);
    SimulatorConfig c;
    c.kind = SimPacketKind::Calc;
    c.rate_hz = 60;
    c.source = SimSource::BvhFile;
    c.path = path;
    return c;
}

SimulatorConfig calc_config(int rate) {
    SimulatorConfig c;
    c.kind = SimPacketKind::Calc;
    c.rate_hz = rate;
    return c;
}

} // namespace

TEST_CASE("simulated Calc: velocity, acceleration and gyro agree with the positions and orientations") {
    const int rate = 120;
    const float dt = 1.0f / rate;
    Simulator sim;
    REQUIRE(sim.open(calc_config(rate)));
    auto prev = std::make_unique<CalcFrame>(), cur = std::make_unique<CalcFrame>();
    sim.calc_frame(0, 10, *prev);
    float worst_velocity = 0, worst_accel = 0, worst_gyro = 0;
    for (uint64_t t = 11; t < 11 + 2 * 132; ++t) { // two gait cycles
        sim.calc_frame(0, t, *cur);
        for (int b = 0; b < kBoneCount; ++b) {
            const CalcBodyPart &p0 = prev->parts[size_t(b)], &p1 = cur->parts[size_t(b)];
            // Joint velocity is the change of joint position.
            const glm::vec3 v = (p1.position - p0.position) / dt;
            worst_velocity = std::max(worst_velocity, glm::length(v - p1.velocity));
            // The sensor-frame acceleration, turned into the global frame, is the change of velocity.
            const glm::vec3 a = quat_xyzw(p1.sensor_quat) * p1.accel;
            worst_accel = std::max(worst_accel, glm::length(a - (p1.velocity - p0.velocity) / dt));
            // The gyro, integrated over one step from the previous orientation, gives this one.
            const glm::quat q = integrate(quat_xyzw(p0.sensor_quat), p1.gyro, dt);
            worst_gyro = std::max(worst_gyro, 1.0f - std::fabs(glm::dot(q, quat_xyzw(p1.sensor_quat))));
        }
        std::swap(prev, cur);
    }
    CHECK(worst_velocity < 1e-3f); // m/s
    CHECK(worst_accel < 0.05f);    // m/s², float rounding of differences of differences
    CHECK(worst_gyro < 1e-6f);
}

TEST_CASE("simulated Calc: accelerations carry no gravity and no spikes") {
    const int rate = 120;
    const int cycle = 132; // ticks per 1.1 s gait cycle
    Simulator sim;
    REQUIRE(sim.open(calc_config(rate)));
    auto f = std::make_unique<CalcFrame>();
    std::vector<float> hips;
    glm::vec3 hips_sum(0);
    float peak = 0;
    for (uint64_t t = 2; t < 2 + 3 * cycle; ++t) {
        sim.calc_frame(0, t, *f);
        for (int b = 0; b < kBoneCount; ++b) {
            peak = std::max(peak, glm::length(f->parts[size_t(b)].accel));
        }
        const CalcBodyPart& h = f->parts[0];
        hips.push_back(glm::length(h.accel));
        hips_sum += quat_xyzw(h.sensor_quat) * h.accel;
    }
    // Over whole gait cycles the hips come back to the same vertical speed, so the mean vertical
    // acceleration is 0; with gravity left in it would be 9.81 m/s².
    const glm::vec3 mean = hips_sum / float(3 * cycle);
    CAPTURE(mean.y);
    CHECK(std::fabs(mean.y) < 0.2f);
    // A walk's hips: a few m/s², like a real walking performer.
    CAPTURE(median(hips));
    CHECK(median(hips) < 5.0f);
    // No part spikes to the hundreds of m/s² that a kinked gait curve produces.
    CAPTURE(peak);
    CHECK(peak < 40.0f);
    MESSAGE("hips |accel| median ", median(hips), " m/s2, mean vertical ", mean.y,
            " m/s2, peak over all parts ", peak, " m/s2");
}

TEST_CASE("simulated Calc: a performer standing still reads zero acceleration and zero gyro") {
    // A BVH file whose rows all hold the same pose: nothing moves.
    std::string path;
    const SimulatorConfig c = file_calc_config(
        "still",
        "HIERARCHY\nROOT Hips\n{\n OFFSET 0 91.43 0\n CHANNELS 6 Xposition Yposition Zposition Yrotation "
        "Xrotation Zrotation\n JOINT RightUpLeg\n {\n  OFFSET -9.25 0 0\n  CHANNELS 3 Yrotation Xrotation "
        "Zrotation\n  End Site\n  {\n   OFFSET 0 -41.87 0\n  }\n }\n}\nMOTION\nFrames: 3\nFrame Time: "
        "0.0166667\n"
        "0 91.43 0 10 5 0 0 -20 0\n0 91.43 0 10 5 0 0 -20 0\n0 91.43 0 10 5 0 0 -20 0\n",
        path);
    Simulator sim;
    std::string error;
    REQUIRE_MESSAGE(sim.open(c, &error), error);
    auto f = std::make_unique<CalcFrame>();
    sim.calc_frame(0, 5, *f);
    for (int b = 0; b < kBoneCount; ++b) {
        CHECK(glm::length(f->parts[size_t(b)].accel) < 1e-3f);
        CHECK(glm::length(f->parts[size_t(b)].gyro) < 1e-3f);
        CHECK(glm::length(f->parts[size_t(b)].velocity) < 1e-4f);
    }
    std::remove(path.c_str());
}

TEST_CASE("simulated Calc: lost is set on the 42 parts without a suit sensor, as Axis Studio does") {
    Simulator sim;
    REQUIRE(sim.open(calc_config(60)));
    auto f = std::make_unique<CalcFrame>();
    sim.calc_frame(0, 3, *f);
    REQUIRE(f->body_count == kBoneCount);
    int lost = 0;
    for (int b = 0; b < kBoneCount; ++b) {
        const uint32_t flag = f->parts[size_t(b)].lost;
        CHECK((flag == 0 || flag == 1));
        lost += flag == 1;
        CHECK(flag == (has_body_sensor(b) ? 0u : 1u));
    }
    CHECK(lost == 42);
    auto bone = [](const char* name) { return find_bone(SkeletonKind::AxisStudio, name); };
    for (const char* sensor : {"Hips", "Head", "Spine2", "RightForeArm", "LeftHand", "RightFoot"}) {
        CAPTURE(sensor);
        CHECK(f->parts[size_t(bone(sensor))].lost == 0);
    }
    for (const char* synthesised :
         {"Spine", "Spine1", "Neck", "Neck1", "RightHandIndex2", "LeftInHandPinky"}) {
        CAPTURE(synthesised);
        CHECK(f->parts[size_t(bone(synthesised))].lost == 1);
    }
}

TEST_CASE("simulated walk: heels and toes meet the floor and never go through it") {
    // Checked on the decoded BVH stream, the way a receiver sees it.
    SimulatorConfig c;
    c.rate_hz = 120;
    c.avatar_count = 2;
    Simulator sim;
    REQUIRE(sim.open(c));
    const BoneTable& table = bone_table(SkeletonKind::AxisStudio);
    for (int avatar = 0; avatar < 2; ++avatar) {
        float lowest_ever = 1e9f, highest_lowest = -1e9f, lowest_joint = 1e9f;
        for (uint64_t t = 0; t < 2 * 132; ++t) {
            BvhFrame f;
            sim.bvh_frame(avatar, t, f);
            SkeletonPose pose;
            for (int b = 0; b < kBoneCount; ++b) {
                pose.offset[size_t(b)] = f.position(b);
                pose.rotation[size_t(b)] = f.rotation(b);
            }
            std::array<glm::quat, kBoneCount> rot;
            std::array<glm::vec3, kBoneCount> pos;
            pose.global(table, rot, pos);
            float lowest = 1e9f;
            for (size_t foot : {size_t(3), size_t(6)}) {
                lowest =
                    std::min({lowest, toe_point(rot[foot], pos[foot]).y, heel_point(rot[foot], pos[foot]).y});
            }
            for (const glm::vec3& p : pos) {
                lowest_joint = std::min(lowest_joint, p.y);
            }
            lowest_ever = std::min(lowest_ever, lowest);
            highest_lowest = std::max(highest_lowest, lowest);
        }
        CAPTURE(avatar);
        CHECK(lowest_ever > -0.01f);  // cm: never through the floor
        CHECK(highest_lowest < 2.2f); // always standing on it (within the soft contact)
        CHECK(lowest_ever < 0.5f);    // and touching it
        CHECK(lowest_joint > 5.0f);   // ankles above the sole
    }
}

TEST_CASE("simulator: BVH and Calc together, one of each per avatar per tick") {
    SimulatorConfig c;
    REQUIRE(parse_sim_packets("bvh+calc", c));
    CHECK(c.kind == SimPacketKind::BvhB);
    CHECK(c.with_calc);
    SimulatorConfig s;
    REQUIRE(parse_sim_packets("string+calc", s));
    CHECK(s.kind == SimPacketKind::String);
    CHECK_FALSE(parse_sim_packets("calc+calc", s));
    CHECK_FALSE(parse_sim_packets("bvh+string", s));
    REQUIRE(parse_sim_packets("calc", s));
    CHECK(s.kind == SimPacketKind::Calc);
    CHECK_FALSE(s.with_calc);

    c.avatar_count = 2;
    DecodedStream stream;
    REQUIRE(stream.sim.open(c));
    const AnyFrame& any = *stream.frame;
    for (uint32_t tick = 0; tick < 3; ++tick) {
        REQUIRE(stream.next_batch() == 4);
        for (uint32_t a = 0; a < 2; ++a) {
            REQUIRE(stream.next_frame());
            CHECK(any.kind == FrameKind::Bvh);
            CHECK(any.avatar_index() == a);
            CHECK(any.frame_index() == tick);
            const glm::vec3 hips_cm = any.bvh.position(0);
            REQUIRE(stream.next_frame());
            CHECK(any.kind == FrameKind::Calc);
            CHECK(any.avatar_index() == a);
            CHECK(any.frame_index() == tick);
            // The same instant: the Calc Hips position is the BVH Hips position in metres.
            CHECK(glm::length(any.calc.parts[0].position - hips_cm * 0.01f) < 1e-5f);
        }
        CHECK_FALSE(stream.next_frame());
    }
}

TEST_CASE("simulator: generation B frames carry a running timecode from 01:00:00:00") {
    SimulatorConfig c;
    c.rate_hz = 60;
    DecodedStream stream;
    REQUIRE(stream.sim.open(c));
    for (uint64_t tick = 0; tick < 3 * 60 + 1; ++tick) {
        stream.next_batch();
        REQUIRE(stream.next_frame());
        REQUIRE(stream.frame->bvh.timecode.has_value());
        const Timecode& tc = *stream.frame->bvh.timecode;
        CHECK(tc.hour == 1);
        CHECK(tc.minute == 0);
        CHECK(tc.second == tick / 60);
        CHECK(tc.frame == (tick % 60) / 2); // 30 timecode frames per second at 60 Hz
    }
}

TEST_CASE("simulator: Calc of an Axis Neuron file is Axis Neuron's own Calc frame") {
    // A file with Spine3 is an Axis Neuron skeleton (docs/protocol.md §5.2).
    std::string path;
    const SimulatorConfig c = file_calc_config(
        "neuron",
        "HIERARCHY\nROOT Hips\n{\n OFFSET 0 95 0\n CHANNELS 6 Xposition Yposition Zposition Yrotation "
        "Xrotation "
        "Zrotation\n JOINT Spine\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Yrotation Xrotation Zrotation\n  JOINT "
        "Spine3\n  {\n   OFFSET 0 30 0\n   CHANNELS 3 Yrotation Xrotation Zrotation\n   End Site\n   {\n    "
        "OFFSET 0 10 0\n   }\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0166667\n"
        "0 95 0 0 0 0 0 10 0 0 0 20\n0 96 0 5 0 0 0 12 0 0 0 25\n",
        path);
    DecodedStream stream;
    std::string error;
    REQUIRE_MESSAGE(stream.sim.open(c, &error), error);
    CHECK(stream.sim.skeleton() == SkeletonKind::AxisNeuron);
    stream.next_batch();
    stream.next_batch();
    REQUIRE(stream.next_frame());
    const LegacyCalcFrame& legacy = stream.frame->legacy;
    CHECK(stream.frame->kind == FrameKind::CalcLegacy);
    CHECK(legacy.version == kVersionAxisNeuron);
    CHECK(legacy.bone_count == kBoneCount);
    CHECK(legacy.extra_count == 2); // the foot contact flags
    auto studio = std::make_unique<CalcFrame>();
    stream.sim.calc_frame(0, 1, *studio);
    for (int i = 0; i < kBoneCount; ++i) {
        // Axis Neuron's body order, quaternions w first, the same motion.
        const CalcBodyPart& part = studio->parts[size_t(legacy_calc_to_bvh_index(i))];
        const LegacyCalcBone& bone = legacy.bones[size_t(i)];
        CHECK(glm::length(bone.position - part.position) < 1e-6f);
        CHECK(bone.quat_wxyz.x == part.bone_quat.w);
        CHECK(glm::length(bone.gyro - part.gyro) < 1e-6f);
    }
    std::remove(path.c_str());
}
