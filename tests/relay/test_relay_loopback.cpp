// Stage -> viewer through the relay with real receive threads: a simulated stage receiver fills
// its RelayOutbox, a pump thread (playing Godot's main thread and SceneMultiplayer) hands the
// packets to a viewer receiver on Transport::Relay, and the viewer's frames, stats and record queue
// are those of the stage within the error budget. Packets of other peers, malformed packets and a
// flood are counted and change nothing.
#include "core/net/receiver.h"
#include "core/relay/pose_packet.h"
#include "core/relay/relay_inbox.h"
#include "core/relay/relay_outbox.h"
#include "core/sim/simulated_source.h"
#include "net/net_test_util.h"
#include "relay/relay_test_util.h"
#include "support/alloc_counter.h"

#include <atomic>
#include <doctest/doctest.h>
#include <map>
#include <mutex>
#include <thread>

using namespace axis;
using namespace axis::relay;
using namespace axis::test;

namespace {

// A simulated stage with `avatars` performers at `rate_hz` relaying into `outbox`, and a viewer
// on Transport::Relay; record queues on both when `record`.
void configure_pair(RelayOutbox& outbox, int rate_hz, bool record, ReceiverConfig& stage,
                    ReceiverConfig& viewer) {
    outbox.configure(SkeletonKind::AxisStudio, kDefaultRotationOrder, float(rate_hz));
    stage.transport = Transport::Simulated;
    SimulatorConfig sim;
    sim.rate_hz = rate_hz;
    sim.avatar_count = 4;
    stage.source = simulated_source(sim);
    stage.enable_record_queue = record;
    viewer.transport = Transport::Relay;
    viewer.enable_record_queue = record;
}

} // namespace

TEST_CASE("relay inbox: authority, malformed, awaiting roster and overflow are counted") {
    RelayInbox in;
    in.reset(1, 4);
    SimulatorConfig sc;
    const BvhFrame f = simulated_frames(sc, 1).at(0);
    uint8_t packet[kMaxPosePacketBytes];
    const size_t size = encode_pose_packet(f, 0, kDefaultRotationOrder, packet);
    BvhFrame out;
    CHECK_FALSE(in.push(7, packet, size)); // not the authority
    CHECK(in.push(1, packet, size));
    CHECK_FALSE(in.next(kDefaultRotationOrder, out)); // no roster yet
    CHECK(in.stats().awaiting_roster == 1);
    Roster r;
    entry_from_frame(f, r.entries[0]);
    r.count = 1;
    std::vector<uint8_t> roster;
    encode_roster(r, roster);
    CHECK_FALSE(in.push(3, roster.data(), roster.size())); // a spoofed roster changes nothing
    CHECK_FALSE(in.push(1, roster.data(), roster.size() - 1));
    CHECK(in.roster_skeleton_kind() == -1);
    CHECK_FALSE(in.push(1, roster.data(), roster.size())); // accepted (nothing to wake for)
    CHECK(in.roster_skeleton_kind() == int(SkeletonKind::AxisStudio));
    CHECK(in.push(1, packet, size));
    REQUIRE(in.next(kDefaultRotationOrder, out));
    CHECK(out.frame_index == f.frame_index);
    const uint8_t junk[3] = {0x00, 0x01, 0x02};
    CHECK_FALSE(in.push(1, junk, sizeof junk));
    CHECK_FALSE(in.push(1, packet, 0));
    CHECK_FALSE(in.push(1, nullptr, 0));
    packet[1] = 9; // a slot the roster does not list
    CHECK(in.push(1, packet, size));
    CHECK_FALSE(in.next(kDefaultRotationOrder, out));
    packet[1] = 0;
    CHECK(in.push(1, packet, size - 1)); // queued (it looks like a pose packet), refused on decode
    CHECK_FALSE(in.next(kDefaultRotationOrder, out));
    for (int i = 0; i < 10; ++i) {
        in.push(1, packet, size);
    }
    const InboxStats s = in.stats();
    CHECK(s.rejected_sender == 2);
    CHECK(s.rosters == 1);
    CHECK(s.malformed == 5); // truncated roster, junk, two empty packets, wrong size
    CHECK(s.awaiting_roster == 2);
    CHECK(s.overflows == 6); // 4 slots
    CHECK(s.poses == 1);
    CHECK(s.packets == 21);
}

TEST_CASE("relay loopback: a viewer receiver rebuilds the stage's frames through the same pipeline") {
    auto outbox = std::make_shared<RelayOutbox>();
    ReceiverConfig stage_cfg, viewer_cfg;
    configure_pair(*outbox, 120, true, stage_cfg, viewer_cfg);
    stage_cfg.relay_out = outbox;

    Receiver stage, viewer;
    std::string error;
    REQUIRE_MESSAGE(viewer.start(viewer_cfg, &error), error);
    CHECK_FALSE(viewer.connected()); // until the roster
    REQUIRE_MESSAGE(stage.start(stage_cfg, &error), error);

    std::atomic<bool> stop{false};
    std::atomic<uint64_t> rosters{0};
    std::thread pump([&] {
        std::vector<uint8_t> roster;
        PosePacket p;
        for (bool last = false; !last;) {
            last = stop.load(); // one more pass after the stage stopped: every packet is handed on
            if (outbox->take_roster(roster)) {
                viewer.push_relay_packet(1, roster.data(), roster.size());
                ++rosters;
            }
            while (outbox->pop(p)) {
                viewer.push_relay_packet(1, p.bytes.data(), p.size);
                // A hostile peer's copy of every packet, altered: never accepted.
                p.bytes[3] ^= 0x55;
                viewer.push_relay_packet(2, p.bytes.data(), p.size);
                const uint8_t nan_like[4] = {kPoseType, 0, 0xff, 0xff};
                viewer.push_relay_packet(1, nan_like, sizeof nan_like);
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
    });

    // Every frame of both record queues, compared once both are drained.
    std::map<std::pair<uint32_t, uint32_t>, BvhFrame> sent;
    std::vector<BvhFrame> got;
    AnyFrame any;
    auto drain = [&] {
        while (stage.pop_recorded(any)) {
            if (any.kind == FrameKind::Bvh) {
                sent[{any.bvh.avatar_index, any.bvh.frame_index}] = any.bvh;
            }
        }
        while (viewer.pop_recorded(any)) {
            CHECK(any.kind == FrameKind::Bvh);
            got.push_back(any.bvh);
        }
    };
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < until) {
        drain();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    CHECK(viewer.connected());
    CHECK(viewer.relay_stats().poses > 0);
    stage.stop();
    stop = true;
    pump.join();
    std::this_thread::sleep_for(std::chrono::milliseconds(100)); // the viewer's thread empties its ring
    viewer.stop();
    drain();
    size_t compared = 0;
    double worst_deg = 0, worst_cm = 0;
    for (const BvhFrame& g : got) {
        auto it = sent.find({g.avatar_index, g.frame_index});
        REQUIRE(it != sent.end());
        const BvhFrame& s = it->second;
        CHECK(g.avatar_name == s.avatar_name);
        CHECK(g.data_count == s.data_count);
        for (int b = 0; b < kBoneCount; ++b) {
            worst_deg = std::max(worst_deg, angle_deg(s.rotation(b), g.rotation(b)));
        }
        worst_cm = std::max(worst_cm, double(glm::length(s.position(0) - g.position(0))));
        ++compared;
    }

    MESSAGE("compared " << compared << " frames: worst bone " << worst_deg << " deg, hips " << worst_cm * 10
                        << " mm");
    CHECK(compared > 400); // 4 performers x 120 Hz x ~2 s, minus start-up
    CHECK(worst_deg <= 0.05);
    CHECK(worst_cm <= 0.05);
    // On change only: at most once per performer that appears (each appears with its first frame,
    // and a slow machine may read the four first frames in separate TCP reads), never per frame.
    CHECK(rosters.load() >= 1);
    CHECK(rosters.load() <= 4);
    const InboxStats in = viewer.relay_stats();
    const OutboxStats out = outbox->stats();
    CHECK(out.overflows == 0);
    CHECK(in.overflows == 0);
    CHECK(in.rejected_sender == out.packets);
    CHECK(in.malformed == out.packets);
    CHECK(in.poses + in.awaiting_roster == out.packets);
    // The viewer's stats are the socket path's: four avatars, every frame counted, none missing
    // beyond those that arrived before the roster.
    std::vector<AvatarInfo> avatars = viewer.avatars();
    REQUIRE(avatars.size() == 4);
    uint64_t frames = 0;
    for (const AvatarInfo& a : avatars) {
        frames += a.stats.frames;
        CHECK(a.stats.motion.frames_missing == 0);
    }
    CHECK(frames == in.poses);
    CHECK(viewer.stats().decode_errors == 0);
}

TEST_CASE("relay loopback: steady-state frames make no heap allocation on either side") {
    auto outbox = std::make_shared<RelayOutbox>();
    ReceiverConfig stage_cfg, viewer_cfg;
    configure_pair(*outbox, 240, false, stage_cfg, viewer_cfg);
    stage_cfg.relay_out = outbox;
    Receiver stage, viewer;
    REQUIRE(viewer.start(viewer_cfg));
    REQUIRE(stage.start(stage_cfg));
    std::vector<uint8_t> roster;
    roster.reserve(1 << 16);
    PosePacket p;
    auto pump = [&] {
        if (outbox->take_roster(roster)) {
            viewer.push_relay_packet(1, roster.data(), roster.size());
        }
        while (outbox->pop(p)) {
            viewer.push_relay_packet(1, p.bytes.data(), p.size);
            viewer.push_relay_packet(9, p.bytes.data(), p.size); // rejected: costs nothing either
        }
    };
    auto bvh = std::make_unique<BvhFrame>();
    AvatarInfo info;
    REQUIRE(wait_until(
        [&] {
            pump();
            return viewer.avatar(3, info) && info.stats.frames >= 60;
        },
        5000));
    const uint64_t before = viewer.relay_stats().poses;
    uint64_t allocations = 0;
    {
        axis::test::AllocationScope scope;
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
        while (std::chrono::steady_clock::now() < until) {
            pump();
            for (uint32_t a = 0; a < 4; ++a) {
                viewer.latest_bvh(a, *bvh);
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        allocations = scope.count();
    }
    const uint64_t frames = viewer.relay_stats().poses - before;
    stage.stop();
    viewer.stop();
    MESSAGE(frames << " relayed frames, " << allocations << " allocations");
    CHECK(frames > 200);
    CHECK(allocations == 0);
}
