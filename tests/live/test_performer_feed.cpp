// PerformerFeed: one decode (Euler -> quaternion + FK) per stream frame per avatar, on the receive
// thread, however many consumers read it, on frames from a real Receiver fed by the in-process
// simulator through the session's PoseHub.
#include "core/live/performer_feed.h"
#include "core/live/pose_hub.h"
#include "core/net/receiver.h"
#include "core/sim/simulated_source.h"
#include "net/net_test_util.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>
#include <set>

using namespace axis;
using axis::test::wait_until;

namespace {

ReceiverConfig
simulated(int rate_hz, int avatars, bool record,
          const SourceSkeleton& skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio)) {
    ReceiverConfig rc;
    rc.observer = std::make_shared<PoseHub>(skeleton);
    rc.transport = Transport::Simulated;
    SimulatorConfig sim;
    sim.rate_hz = rate_hz;
    sim.avatar_count = avatars;
    sim.first_frame_index = 100;
    rc.source = simulated_source(sim);
    rc.enable_record_queue = record;
    return rc;
}

// The session's hub, as the feed reads it.
std::shared_ptr<const PoseHub> hub_of(const ReceiverConfig& rc) {
    return std::static_pointer_cast<const PoseHub>(rc.observer);
}

// Starts the receiver session `rc` and points the feed at its hub, as AxisMocapReceiver::start does.
void start_session(Receiver& rx, PerformerFeed& feed, const ReceiverConfig& rc) {
    std::string error;
    REQUIRE_MESSAGE(rx.start(rc, &error), error);
    feed.set_hub(hub_of(rc));
}

struct Run {
    uint64_t new_frames = 0;    // distinct sequences the consumers saw
    uint64_t decodes = 0;       // poses the receive thread made in the window
    uint64_t stream_frames = 0; // BVH frames the receiver took in the whole session
    uint64_t session_poses = 0; // poses the receive thread made in the whole session
    uint64_t local_decodes = 0; // poses the feed made on the consumers' thread
};

// A game loop at ~250 Hz against a 120 Hz stream: `consumers` readers of avatar 0 per tick.
Run run_consumers(int consumers, int ms) {
    Receiver rx;
    PerformerFeed feed;
    const ReceiverConfig rc = simulated(120, 1, false);
    const auto hub = hub_of(rc);
    start_session(rx, feed, rc);
    REQUIRE(wait_until([&] { return feed.latest(0) != nullptr; }, 5000));
    const uint64_t decodes_before = hub->poses();
    const uint64_t local_before = feed.decode_count();
    std::set<uint64_t> sequences;
    auto check = std::make_unique<PerformerFrame>();
    auto raw = std::make_unique<BvhFrame>();
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < until) {
        for (int c = 0; c < consumers; ++c) {
            const PerformerFrame* f = feed.latest(0);
            REQUIRE(f != nullptr);
            sequences.insert(f->sequence);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
    rx.stop();
    // The cached pose is the decode of the mailbox frame (nothing stale, nothing skipped).
    FrameInfo info;
    REQUIRE(rx.latest_bvh(0, *raw, &info));
    const PerformerFrame* f = feed.latest(0);
    CHECK(f->sequence == info.sequence);
    CHECK(f->frame_index == raw->frame_index);
    pose_from_frame(feed.skeleton(), *raw, check->pose);
    for (int b = 0; b < kBoneCount; ++b) {
        CHECK(f->pose.global_position[size_t(b)] == check->pose.global_position[size_t(b)]);
    }
    Run run;
    run.new_frames = sequences.size() - 1; // minus the frame decoded before the window
    run.decodes = hub->poses() - decodes_before;
    run.stream_frames = rx.stats().frames;
    run.session_poses = hub->poses();
    run.local_decodes = feed.decode_count() - local_before;
    return run;
}

} // namespace

TEST_CASE("performer feed: FK runs once per stream frame with 1 and with 4 consumers of an avatar") {
    const Run one = run_consumers(1, 300);
    const Run four = run_consumers(4, 300);
    MESSAGE("1 consumer: " << one.decodes << " decodes for " << one.new_frames << " new frames; 4 consumers: "
                           << four.decodes << " decodes for " << four.new_frames << " new frames");
    REQUIRE(one.new_frames > 10);
    REQUIRE(four.new_frames > 10);
    // Every stream frame is posed exactly once, whatever the number of consumers, and every new
    // frame a consumer saw is one of those poses; the render ticks that found the same frame
    // copied nothing.
    CHECK(one.session_poses == one.stream_frames);
    CHECK(four.session_poses == four.stream_frames);
    CHECK(one.decodes >= one.new_frames);
    CHECK(four.decodes >= four.new_frames);
    // The receive thread poses: the consumers' thread only copies poses, from the first frame on.
    MESSAGE("decoded on the consumers' thread: " << one.local_decodes << " and " << four.local_decodes);
    CHECK(one.local_decodes == 0);
    CHECK(four.local_decodes == 0);
}

TEST_CASE("performer feed: a new session with another skeleton is posed with its rotation order") {
    Receiver rx;
    PerformerFeed feed;
    start_session(rx, feed, simulated(60, 1, false));
    REQUIRE(wait_until([&] { return feed.latest(0) != nullptr; }, 5000));
    rx.stop();
    const SourceSkeleton first_skeleton = feed.skeleton();
    const uint64_t sequence = feed.latest(0)->sequence;
    CHECK(feed.latest(0)->sequence == sequence); // same frame: the same pose, nothing copied
    CHECK(feed.skeleton().kind == SkeletonKind::AxisStudio);
    // The skeleton is the session's: another one is another session, with its own hub.
    const ReceiverConfig zxy_config =
        simulated(60, 1, false, SourceSkeleton::standard(SkeletonKind::AxisNeuron, RotationOrder::ZXY));
    feed.set_hub(hub_of(zxy_config));
    CHECK(feed.latest(0) == nullptr); // the last session's frames are forgotten
    start_session(rx, feed, zxy_config);
    CHECK(feed.skeleton().kind == SkeletonKind::AxisNeuron);
    REQUIRE(wait_until([&] { return feed.latest(0) != nullptr; }, 5000));
    rx.stop();
    const PerformerFrame* f = feed.latest(0);
    // The pose is the new skeleton's decode of that very frame.
    BvhFrame raw;
    FrameInfo info;
    REQUIRE(rx.latest_bvh(0, raw, &info));
    CHECK(f->sequence == info.sequence);
    auto want = std::make_unique<SourcePose>();
    pose_from_frame(feed.skeleton(), raw, *want);
    auto yxz = std::make_unique<SourcePose>(); // the same frame as the first session would pose it
    pose_from_frame(first_skeleton, raw, *yxz);
    int changed = 0; // decoded in ZXY now: every bone rotating about two or more axes differs
    for (int b = 0; b < kBoneCount; ++b) {
        CHECK(f->pose.local_rotation[size_t(b)] == want->local_rotation[size_t(b)]);
        changed +=
            glm::abs(glm::dot(f->pose.local_rotation[size_t(b)], yxz->local_rotation[size_t(b)])) < 0.99999f;
    }
    CHECK(changed > 5);
    CHECK(feed.latest(7) == nullptr); // no such avatar
    CHECK(feed.latest(-1) == nullptr);
    feed.set_hub(nullptr);
    CHECK(feed.latest(0) == nullptr);
}

TEST_CASE("performer feed: taps get every frame of their avatar in order, decoded once per frame") {
    Receiver rx;
    PerformerFeed feed;
    start_session(rx, feed, simulated(240, 2, true));
    const int a0 = feed.open_tap(0);
    const int b0 = feed.open_tap(0); // a second consumer of avatar 0
    const int a1 = feed.open_tap(1);
    REQUIRE(wait_until([&] { return rx.recorded_pending() >= 2 * 60; }, 5000));
    rx.stop();
    const size_t pending = rx.recorded_pending();
    feed.drain(rx);
    CHECK(rx.recorded_pending() == 0);
    std::vector<uint32_t> indices[3];
    const int taps[3] = {a0, b0, a1};
    for (int t = 0; t < 3; ++t) {
        uint64_t last_sequence = 0;
        while (const PerformerFrame* f = feed.next(taps[t])) {
            CHECK(f->sequence > last_sequence);
            last_sequence = f->sequence;
            indices[t].push_back(f->frame_index);
        }
    }
    CHECK(indices[0].size() + indices[2].size() == pending);
    CHECK(indices[0] == indices[1]);
    for (int t : {0, 2}) {
        REQUIRE(!indices[t].empty());
        CHECK(indices[t].front() == 100); // the first frame the simulator sent
        for (size_t i = 1; i < indices[t].size(); ++i) {
            CHECK(indices[t][i] == indices[t][i - 1] + 1); // no frame lost
        }
    }
    // Avatar 0 had two taps: still one decode per frame.
    CHECK(feed.decode_count() == pending);
    CHECK(feed.tap_overflows(a0) == 0);
    feed.close_tap(b0);
    CHECK(feed.next(b0) == nullptr);
}

TEST_CASE(
    "performer feed: a tap that is not read keeps every frame of the record window, past its first size") {
    Receiver rx;
    PerformerFeed feed;
    start_session(rx, feed, simulated(240, 1, true));
    const int tap = feed.open_tap(0);
    const size_t want = PerformerFeed::kTapFrames + 40;
    REQUIRE(wait_until([&] { return rx.recorded_pending() >= want; }, 10000));
    rx.stop();
    const size_t pending = rx.recorded_pending();
    feed.drain(rx);
    // About 2.3 s of the stream: within the record window, so the tap grew instead of losing any
    // (losses past the window: tests/net/test_record_window.cpp).
    CHECK(feed.tap_overflows(tap) == 0);
    size_t kept = 0;
    uint32_t first = 0;
    while (const PerformerFrame* f = feed.next(tap)) {
        if (kept++ == 0) {
            first = f->frame_index;
        }
    }
    CHECK(kept == pending);
    CHECK(first == 100);
}

TEST_CASE("performer feed: the steady state makes no heap allocation") {
    Receiver rx;
    PerformerFeed feed;
    start_session(rx, feed, simulated(240, 2, true));
    const int tap = feed.open_tap(1);
    REQUIRE(wait_until([&] { return feed.latest(0) && feed.latest(1); }, 5000));
    feed.drain(rx);
    while (feed.next(tap)) {
    }
    uint64_t decodes = feed.decode_count();
    test::AllocationScope scope;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (std::chrono::steady_clock::now() < until) {
        feed.latest(0);
        feed.latest(1);
        feed.drain(rx);
        while (feed.next(tap)) {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    const uint64_t allocations = scope.count();
    rx.stop();
    CHECK(feed.decode_count() > decodes + 20);
    CHECK(allocations == 0);
}
