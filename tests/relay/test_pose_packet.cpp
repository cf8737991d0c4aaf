// The relay pose packet: its rotation precision chosen by measurement (0.05 degree budget per bone,
// 0.5 mm for the hips) over uniform random rotations, the simulator's motion and the real sample
// motion (skips without ../shared), and its size against the 1,508-byte raw frame.
#include "core/protocol/encoder.h"
#include "core/relay/pose_packet.h"
#include "core/relay/smallest_three.h"
#include "relay/relay_test_util.h"
#include "support/shared_data.h"

#include <doctest/doctest.h>
#include <random>

using namespace axis;
using namespace axis::relay;
using namespace axis::test;

namespace {

constexpr double kBudgetDeg = 0.05;
constexpr double kBudgetCm = 0.05; // 0.5 mm

glm::quat random_rotation(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    return glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
}

struct Worst {
    double rotation_deg = 0;
    double hips_cm = 0;
};

// Stage frame -> pose packet -> viewer frame, compared bone by bone as rotations (Euler angles may
// differ where two spellings give the same rotation).
Worst round_trip(const std::vector<BvhFrame>& frames, RotationOrder order) {
    Worst w;
    uint8_t packet[kMaxPosePacketBytes];
    RosterEntry entry;
    BvhFrame back;
    for (const BvhFrame& f : frames) {
        REQUIRE(relayable(f));
        entry_from_frame(f, entry);
        const size_t size = encode_pose_packet(f, 3, order, packet);
        REQUIRE(size == pose_packet_size(kBoneCount, f.with_ref));
        REQUIRE(pose_packet_slot(packet, size) == 3);
        std::string error;
        REQUIRE_MESSAGE(decode_pose_packet(packet, size, entry, order, back, &error), error);
        CHECK(back.frame_index == f.frame_index);
        CHECK(back.avatar_index == f.avatar_index);
        CHECK(back.avatar_name == f.avatar_name);
        CHECK(back.version == f.version);
        CHECK(back.data_count == f.data_count);
        CHECK(back.with_disp == f.with_disp);
        CHECK(back.with_ref == f.with_ref);
        if (back.generation != HeaderGeneration::A) {
            CHECK(back.timecode.has_value() == f.timecode.has_value());
            if (f.timecode && back.timecode) {
                CHECK(back.timecode->pack() == f.timecode->pack());
            }
        }
        // The rebuilt frame is one the socket path reads back unchanged.
        std::vector<uint8_t> wire_bytes;
        encode_bvh(back, wire_bytes);
        BvhFrame again;
        REQUIRE_MESSAGE(decode_bvh(wire_bytes.data(), wire_bytes.size(), again, &error), error);
        CHECK(again.frame_index == back.frame_index);
        CHECK(again.generation == back.generation);
        CHECK(again.values == back.values);
        for (int b = 0; b < kBoneCount; ++b) {
            w.rotation_deg =
                std::max(w.rotation_deg, angle_deg(f.rotation(b, order), back.rotation(b, order)));
            if (b > 0 && f.with_disp) {
                CHECK(back.position(b) == f.position(b)); // offsets travel exactly, in the roster
            }
        }
        if (f.with_ref) {
            w.rotation_deg =
                std::max(w.rotation_deg, angle_deg(euler_to_quat(f.reference_euler(), order),
                                                   euler_to_quat(back.reference_euler(), order)));
            w.hips_cm =
                std::max(w.hips_cm, double(glm::length(f.reference_position() - back.reference_position())));
        }
        w.hips_cm = std::max(w.hips_cm, double(glm::length(f.position(0) - back.position(0))));
    }
    return w;
}

} // namespace

TEST_CASE("relay smallest-three: the rotation bits are chosen by measurement against 0.05 degrees") {
    std::mt19937 rng(23);
    std::vector<glm::quat> samples;
    for (int i = 0; i < 200000; ++i) {
        samples.push_back(random_rotation(rng));
    }
    // Where the worst error lives: all four components near 1/2 (the rebuilt largest is smallest
    // there, so each step of the others moves the rotation most). A local search from 20,000 such
    // starts found 0.0497 degrees at 3,250 levels, 0.0394 at 4,096.
    std::normal_distribution<float> jitter(0.0f, 0.01f);
    std::uniform_int_distribution<int> signs(0, 15);
    for (int i = 0; i < 100000; ++i) {
        const int s = signs(rng);
        auto c = [&](int bit) { return (s >> bit & 1 ? -0.5f : 0.5f) + jitter(rng); };
        samples.push_back(glm::normalize(glm::quat(c(0), c(1), c(2), c(3))));
    }
    SimulatorConfig sc;
    sc.avatar_count = 2;
    for (const BvhFrame& f : simulated_frames(sc, 2000)) {
        for (int b = 0; b < kBoneCount; ++b) {
            samples.push_back(f.rotation(b));
        }
    }
    // The real sample motion too, when ../shared is there (its rotations sit where people move).
    if (!shared_data_dir().empty()) {
        SimulatorConfig real;
        real.source = SimSource::BvhFile;
        real.path = shared_data_dir() + "axis_neuron_sample_motion.bvh";
        real.loop = false;
        for (const BvhFrame& f : simulated_frames(real, 100000)) {
            for (int b = 0; b < kBoneCount; ++b) {
                samples.push_back(f.rotation(b));
            }
        }
    }
    double chosen = 0, fewer = 0;
    for (int bits = 32; bits <= 40; ++bits) {
        const uint32_t levels = smallest_three_levels(bits);
        double worst = 0;
        for (const glm::quat& q : samples) {
            glm::quat back;
            const uint64_t code = pack_smallest_three(q, levels);
            REQUIRE(code < (uint64_t(1) << bits));
            REQUIRE(unpack_smallest_three(code, levels, back));
            worst = std::max(worst, angle_deg(q, back));
        }
        MESSAGE(bits << " bits per bone (" << levels << " levels per component): worst " << worst
                     << " degrees over " << samples.size() << " rotations");
        if (bits == kBitsPerRotation) {
            chosen = worst;
        } else if (bits == kBitsPerRotation - 1) {
            fewer = worst;
        }
    }
    CHECK(kRotationLevels == smallest_three_levels(kBitsPerRotation));
    CHECK(chosen <= kBudgetDeg);
    CHECK(fewer > kBudgetDeg); // one bit less would not meet the budget: the choice is the smallest
}

TEST_CASE("relay smallest-three: the levels are the most whose codes fit the bits") {
    for (int bits = 8; bits <= 56; ++bits) {
        const uint64_t n = smallest_three_levels(bits);
        CHECK(4 * n * n * n <= (uint64_t(1) << bits));
        CHECK(4 * (n + 1) * (n + 1) * (n + 1) > (uint64_t(1) << bits));
    }
    CHECK(smallest_three_levels(38) == 4096); // format 1's 12 bits a component
}

TEST_CASE("relay smallest-three: a code no encoder writes is refused and still yields a unit rotation") {
    const uint64_t n = kRotationLevels;
    // All three small components at +1/sqrt2: their squares sum to 1.5.
    const uint64_t code = 3 + 4 * ((n - 1) + n * ((n - 1) + n * (n - 1)));
    CHECK(code == 4 * n * n * n - 1);
    glm::quat q;
    CHECK_FALSE(unpack_smallest_three(code, kRotationLevels, q));
    CHECK(std::fabs(glm::length(q) - 1.0f) < 1e-6f);
    // Codes past the mixed-radix range (the 37 bits hold more than 4 * levels^3).
    for (uint64_t past : {4 * n * n * n, 4 * n * n * n + 1, (uint64_t(1) << kBitsPerRotation) - 1}) {
        CHECK_FALSE(unpack_smallest_three(past, kRotationLevels, q));
        CHECK(std::fabs(glm::length(q) - 1.0f) < 1e-6f);
    }
    // q and -q encode the same.
    const glm::quat r = glm::normalize(glm::quat(0.3f, -0.5f, 0.7f, 0.1f));
    CHECK(pack_smallest_three(r, kRotationLevels) == pack_smallest_three(-r, kRotationLevels));
}

TEST_CASE("relay pose packet: the simulator's motion comes back within 0.05 degrees and 0.5 mm") {
    for (RotationOrder order : {RotationOrder::YXZ, RotationOrder::ZXY, RotationOrder::XYZ}) {
        for (bool with_ref : {false, true}) {
            for (bool with_disp : {true, false}) {
                SimulatorConfig sc;
                sc.avatar_count = 3;
                sc.rotation_order = order;
                sc.with_ref = with_ref;
                sc.with_disp = with_disp;
                const std::vector<BvhFrame> frames = simulated_frames(sc, 1200);
                REQUIRE(frames.size() == 1200);
                const Worst w = round_trip(frames, order);
                const std::string what =
                    std::string(to_string(order)) + (with_ref ? " +ref" : "") + (with_disp ? " +disp" : "");
                MESSAGE(what << ": worst bone " << w.rotation_deg << " deg, hips " << w.hips_cm * 10
                             << " mm");
                CHECK(w.rotation_deg <= kBudgetDeg);
                CHECK(w.hips_cm <= kBudgetCm);
            }
        }
    }
}

TEST_CASE(
    "relay pose packet: string, generation A and generation C frames come back as frames the decoder reads") {
    for (SimPacketKind kind : {SimPacketKind::String, SimPacketKind::BvhA, SimPacketKind::BvhB}) {
        for (bool prop : {false, true}) {
            SimulatorConfig sc;
            sc.kind = kind;
            sc.prop = prop && kind == SimPacketKind::BvhB; // generation C
            const std::vector<BvhFrame> frames = simulated_frames(sc, 100);
            REQUIRE(frames.size() == 100);
            const Worst w = round_trip(frames, kDefaultRotationOrder);
            CHECK(w.rotation_deg <= kBudgetDeg);
            CHECK(w.hips_cm <= kBudgetCm);
        }
    }
}

TEST_CASE("relay pose packet: the real sample motion comes back within budget (skips without ../shared)" *
          doctest::skip(shared_data_absent("relay pose packet over the real sample motion"))) {
    SimulatorConfig sc;
    sc.source = SimSource::BvhFile;
    sc.path = shared_data_dir() + "axis_neuron_sample_motion.bvh";
    sc.loop = false;
    const std::vector<BvhFrame> frames = simulated_frames(sc, 100000);
    REQUIRE(!frames.empty());
    const Worst w = round_trip(frames, kDefaultRotationOrder);
    MESSAGE("sample motion, " << frames.size() << " frames: worst bone " << w.rotation_deg << " deg, hips "
                              << w.hips_cm * 10 << " mm");
    CHECK(w.rotation_deg <= kBudgetDeg);
    CHECK(w.hips_cm <= kBudgetCm);
}

TEST_CASE("relay pose packet: bytes per performer per frame against the raw frame") {
    SimulatorConfig sc;
    const std::vector<BvhFrame> frames = simulated_frames(sc, 1);
    REQUIRE(frames.size() == 1);
    std::vector<uint8_t> raw;
    encode_bvh(frames[0], raw);
    uint8_t packet[kMaxPosePacketBytes];
    const size_t size = encode_pose_packet(frames[0], 0, kDefaultRotationOrder, packet);
    MESSAGE("pose packet " << size << " B against " << raw.size() << " B raw (with displacement): "
                           << double(raw.size()) / double(size) << "x smaller");
    CHECK(size == 292);
    CHECK(raw.size() == 1480);
    CHECK(pose_packet_size(kBoneCount, true) == 306);
    CHECK(kMaxPosePacketBytes >= pose_packet_size(kBoneCount, true));
}

TEST_CASE("relay pose packet: hostile packets are refused") {
    SimulatorConfig sc;
    const BvhFrame f = simulated_frames(sc, 1).at(0);
    RosterEntry entry;
    entry_from_frame(f, entry);
    uint8_t packet[kMaxPosePacketBytes + 8] = {};
    const size_t size = encode_pose_packet(f, 0, kDefaultRotationOrder, packet);
    BvhFrame out;
    std::string error;
    REQUIRE(decode_pose_packet(packet, size, entry, kDefaultRotationOrder, out));
    for (size_t n = 0; n < size + 8; ++n) {
        if (n != size) {
            CHECK_FALSE(decode_pose_packet(packet, n, entry, kDefaultRotationOrder, out, &error));
        }
    }
    CHECK(pose_packet_slot(packet, 3) == -1);
    RosterEntry with_ref = entry;
    with_ref.with_ref = true; // the roster says the layout differs: the size no longer matches
    CHECK_FALSE(decode_pose_packet(packet, size, with_ref, kDefaultRotationOrder, out, &error));
    // The packet's own reference flag (which frames it in a datagram) must agree with the roster.
    CHECK(pose_packet_claimed_size(packet, size) == size);
    packet[1] |= kSlotWithRef;
    CHECK(pose_packet_claimed_size(packet, size) == pose_packet_size(kBoneCount, true));
    CHECK(pose_packet_slot(packet, size) == 0);
    CHECK_FALSE(decode_pose_packet(packet, size, entry, kDefaultRotationOrder, out, &error));
    packet[1] &= uint8_t(~kSlotWithRef);
    CHECK(pose_packet_claimed_size(packet, 1) == 0);
    uint8_t bad[kMaxPosePacketBytes];
    std::memcpy(bad, packet, size);
    bad[0] = kRosterType;
    CHECK_FALSE(decode_pose_packet(bad, size, entry, kDefaultRotationOrder, out, &error));
    std::memset(bad + kPoseHeaderBytes + kPositionBytes, 0xff, size - kPoseHeaderBytes - kPositionBytes);
    bad[0] = kPoseType;
    CHECK_FALSE(decode_pose_packet(bad, size, entry, kDefaultRotationOrder, out, &error));
    CHECK(error == "pose packet holds a value that is no rotation");
    // Positions out of range are clamped by the encoder, never wrapped.
    BvhFrame far = f;
    far.values[size_t(far.layout().offset(0))] = 1e9f;
    far.values[size_t(far.layout().offset(0)) + 1] = std::nanf("");
    bool clamped = false;
    encode_pose_packet(far, 0, kDefaultRotationOrder, packet, &clamped);
    CHECK(clamped);
    REQUIRE(decode_pose_packet(packet, size, entry, kDefaultRotationOrder, out));
    CHECK(out.position(0).x == doctest::Approx(kPositionMax * kPositionStepCm));
    CHECK(out.position(0).y == 0.0f);
}
