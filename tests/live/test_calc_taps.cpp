// CalcTaps: every Calc frame of a tapped avatar, once and in order, out of a real Receiver's record
// queue (the in-process simulator sends BVH and Calc interleaved, as Axis Studio does with both
// broadcasts on), whatever the reader's pace; a ring nobody reads counts what it loses.
#include "core/live/calc_taps.h"
#include "core/live/performer_feed.h"
#include "core/net/receiver.h"
#include "core/protocol/encoder.h"
#include "core/sim/simulated_source.h"
#include "net/net_test_util.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>

using namespace axis;
using axis::test::wait_until;

namespace {

ReceiverConfig interleaved(int rate_hz, int avatars) {
    ReceiverConfig rc;
    rc.transport = Transport::Simulated;
    SimulatorConfig sim;
    sim.rate_hz = rate_hz;
    sim.avatar_count = avatars;
    sim.with_calc = true; // one BVH and one Calc frame per avatar and tick
    sim.first_frame_index = 500;
    rc.source = simulated_source(sim);
    rc.enable_record_queue = true;
    return rc;
}

uint64_t calc_frames_received(const Receiver& rx, uint32_t avatar) {
    AvatarInfo info;
    return rx.avatar(avatar, info) ? info.stats.calc.frames : 0;
}

} // namespace

TEST_CASE("calc taps: every Calc frame of the tapped avatar, once, in order, beside the BVH taps") {
    Receiver rx;
    PerformerFeed feed;
    CalcTaps calc;
    const int tap = calc.open(1);
    const int bvh_tap = feed.open_tap(1); // the BVH frames of the same avatar go their own way
    std::string error;
    REQUIRE_MESSAGE(rx.start(interleaved(240, 2), &error), error);
    std::vector<uint32_t> indices;
    std::vector<uint64_t> sequences;
    uint64_t bvh_frames = 0;
    auto read = [&] {
        feed.drain(rx, &calc);
        while (const CalcTapFrame* f = calc.next(tap)) {
            REQUIRE(f->calc() != nullptr);
            CHECK(f->info.kind == FrameKind::Calc);
            CHECK(f->info.avatar_index == 1);
            CHECK(f->calc()->avatar_index == 1);
            CHECK(f->calc()->body_count > 0);
            indices.push_back(f->frame_index());
            sequences.push_back(f->info.sequence);
        }
        while (feed.next(bvh_tap)) {
            ++bvh_frames;
        }
    };
    // A slow reader: the frames wait in the record queue, then in the ring, never in a mailbox.
    REQUIRE(wait_until(
        [&] {
            read();
            return indices.size() >= 300;
        },
        10000));
    rx.stop();
    read();
    REQUIRE(rx.stats().record_overflows == 0);
    CHECK(calc.overflows(tap) == 0);
    CHECK(indices.size() == calc_frames_received(rx, 1)); // every frame the receiver counted
    CHECK(indices.front() == 500);
    for (size_t i = 1; i < indices.size(); ++i) {
        REQUIRE(indices[i] == indices[i - 1] + 1); // no gap, no repeat
        REQUIRE(sequences[i] > sequences[i - 1]);
    }
    CHECK(bvh_frames > 0); // the BVH tap still gets its frames from the same pass
    CHECK(calc.pending(tap) == 0);
}

TEST_CASE("calc taps: a tap nobody reads keeps the newest frames and counts the lost ones") {
    Receiver rx;
    PerformerFeed feed;
    CalcTaps calc;
    const size_t capacity = 32;
    const int tap = calc.open(0, capacity);
    const int other = calc.open(0); // a second reader of the avatar, with room for everything
    std::string error;
    REQUIRE_MESSAGE(rx.start(interleaved(240, 1), &error), error);
    REQUIRE(wait_until([&] { return calc_frames_received(rx, 0) >= 100; }, 10000));
    rx.stop();
    REQUIRE(rx.stats().record_overflows == 0);
    const uint64_t sent = calc_frames_received(rx, 0);
    feed.drain(rx, &calc); // one late drain: `sent` frames into a ring of 32
    CHECK(calc.overflows(tap) == sent - capacity);
    CHECK(calc.pending(tap) == capacity);
    uint32_t expected = uint32_t(500 + sent - capacity); // the oldest survivor
    while (const CalcTapFrame* f = calc.next(tap)) {
        CHECK(f->frame_index() == expected++);
    }
    CHECK(expected == 500 + sent);
    CHECK(calc.overflows(other) == 0);
    CHECK(calc.pending(other) == sent);
    calc.close(tap);
    CHECK_FALSE(calc.is_open(tap));
    CHECK(calc.next(tap) == nullptr);
    CHECK(calc.open(3) == tap); // a closed id is reused
}

TEST_CASE("calc taps: a closed tap is no longer counted or filled") {
    Receiver rx;
    PerformerFeed feed;
    CalcTaps calc;
    const int first = calc.open(0, 4096);
    const int second = calc.open(0, 4096);
    CHECK(calc.open_count() == 2);
    CHECK(calc.avatar(second) == 0);
    std::string error;
    REQUIRE_MESSAGE(rx.start(interleaved(240, 1), &error), error);
    REQUIRE(wait_until(
        [&] {
            feed.drain(rx, &calc);
            return calc.pending(first) >= 20;
        },
        10000));
    feed.drain(rx, &calc);
    CHECK(calc.queued() == calc.pending(first) + calc.pending(second)); // each frame once per tap
    calc.close(first);
    calc.close(first); // twice: nothing more happens
    CHECK(calc.open_count() == 1);
    CHECK(calc.avatar(first) == -1);
    const uint64_t queued = calc.queued();
    const size_t pending = calc.pending(second);
    REQUIRE(wait_until(
        [&] {
            feed.drain(rx, &calc);
            return calc.pending(second) >= pending + 20;
        },
        10000));
    CHECK(calc.queued() - queued == calc.pending(second) - pending); // only the open tap's copies
    calc.close(second);
    CHECK(calc.open_count() == 0);
    const uint64_t closed_at = calc.queued();
    const uint64_t received = calc_frames_received(rx, 0);
    REQUIRE(wait_until([&] { return calc_frames_received(rx, 0) >= received + 20; }, 10000));
    feed.drain(rx, &calc);
    rx.stop();
    CHECK(calc.queued() == closed_at); // the stream goes on, no tap is filled
}

TEST_CASE("calc taps: legacy (Axis Neuron) Calc frames keep their own layout") {
    auto legacy = std::make_unique<LegacyCalcFrame>();
    legacy->avatar_index = 2;
    legacy->bone_count = 21;
    legacy->data_count = 21 * 16;
    CalcTaps taps;
    const int tap = taps.open(2);
    for (uint32_t i = 0; i < 3; ++i) {
        legacy->frame_index = 7 + i;
        legacy->bones[4].accel = {float(i), 2.5f, -1.0f};
        std::vector<uint8_t> bytes;
        encode_calc_legacy(*legacy, bytes);
        auto decoded = std::make_unique<AnyFrame>();
        REQUIRE(decode(RawFrame{FrameKind::CalcLegacy, bytes.data(), bytes.size()}, *decoded));
        FrameInfo info;
        info.kind = FrameKind::CalcLegacy;
        info.sequence = 10 + i;
        taps.offer(*decoded, info);
        decoded->kind = FrameKind::Bvh; // not a Calc frame: ignored
        taps.offer(*decoded, info);
        const CalcTapFrame* f = taps.next(tap);
        REQUIRE(f != nullptr);
        REQUIRE(f->legacy() != nullptr);
        CHECK(f->calc() == nullptr);
        CHECK(f->frame_index() == 7 + i);
        CHECK(f->legacy()->bone_count == 21);
        CHECK(f->legacy()->bones[4].accel.x == float(i));
        CHECK(f->info.avatar_index == 2);
        CHECK(taps.next(tap) == nullptr);
    }
}

TEST_CASE("calc taps: the steady state makes no heap allocation") {
    Receiver rx;
    PerformerFeed feed;
    CalcTaps calc;
    const int tap = calc.open(0);
    std::string error;
    REQUIRE_MESSAGE(rx.start(interleaved(240, 2), &error), error);
    uint64_t read = 0;
    REQUIRE(wait_until(
        [&] {
            feed.drain(rx, &calc);
            while (calc.next(tap)) {
                ++read;
            }
            return read > 10;
        },
        5000));
    const uint64_t before = read;
    test::AllocationScope scope;
    // Until 40 more frames went through (the deadline only guards against a stalled receiver).
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (read < before + 40 && std::chrono::steady_clock::now() < until) {
        feed.drain(rx, &calc);
        while (calc.next(tap)) {
            ++read;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    const uint64_t allocations = scope.count();
    rx.stop();
    CHECK(read >= before + 40);
    CHECK(allocations == 0);
}
