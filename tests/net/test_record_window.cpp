// The lossless path's bound is in seconds of the stream (core/net/record_window.h): the record
// queue and the feed's taps keep every frame of a reader's stall shorter than the window, whatever
// the stream's rate, and count exactly what a longer stall loses. Also a real receiver at 16
// performers x 240 Hz whose reader stalls for 1.5 s: nothing lost.
#include "core/live/performer_feed.h"
#include "core/live/tap_set.h"
#include "core/net/receiver.h"
#include "core/net/record_queue.h"
#include "core/net/record_window.h"
#include "core/sim/simulated_source.h"
#include "net/net_test_util.h"

#include <cstring>
#include <doctest/doctest.h>
#include <thread>

using namespace axis;

namespace {

struct TimedFrame {
    int64_t receive_ns = 0;
    uint32_t index = 0;
};
int64_t receive_time_ns(const TimedFrame& f) {
    return f.receive_ns;
}

constexpr int64_t kNs = 1000000000;

// Pushes `seconds` of a `rate` Hz stream of `bytes`-byte frames without reading; returns refusals.
uint64_t stall(RecordQueue& q, double seconds, int rate, size_t bytes, uint32_t& next) {
    std::vector<uint8_t> payload(bytes, 0x5a);
    uint64_t refused = 0;
    const int frames = int(seconds * rate);
    for (int f = 0; f < frames; ++f, ++next) {
        FrameInfo info;
        info.receive_ns = int64_t(next) * kNs / rate;
        info.sequence = next;
        std::memcpy(payload.data(), &next, sizeof next);
        refused += !q.push(info, payload.data(), payload.size());
    }
    return refused;
}

} // namespace

TEST_CASE("record queue: a reader's stall shorter than the record window loses nothing at any rate") {
    for (int rate : {60, 240, 16 * 240}) {
        CAPTURE(rate);
        RecordQueue q;
        q.reset(64); // room for 64 frames at first: far less than any stall below
        uint32_t next = 0;
        CHECK(stall(q, kRecordWindowSeconds - 0.5, rate, 1480, next) == 0);
        CHECK(q.frames() == size_t((kRecordWindowSeconds - 0.5) * rate));
        // Read back in order, every frame once.
        FrameInfo info;
        std::vector<uint8_t> bytes;
        uint32_t expect = 0;
        while (q.pop(info, bytes)) {
            uint32_t got = 0;
            std::memcpy(&got, bytes.data(), sizeof got);
            REQUIRE(got == expect);
            REQUIRE(info.sequence == expect);
            ++expect;
        }
        CHECK(expect == next);
        MESSAGE(rate << " Hz: the ring grew to " << q.capacity_bytes() / 1024 << " KB for a "
                     << kRecordWindowSeconds - 0.5 << " s stall");
        // Once grown, the next stall of the same length allocates nothing more.
        const size_t grown = q.capacity_bytes();
        CHECK(stall(q, kRecordWindowSeconds - 0.5, rate, 1480, next) == 0);
        CHECK(q.capacity_bytes() == grown);
    }
}

TEST_CASE("record queue: a stall past the record window loses exactly the frames beyond it, counted") {
    RecordQueue q;
    q.reset(64);
    uint32_t next = 0;
    const int rate = 240;
    const uint64_t refused = stall(q, 8.0, rate, 1480, next);
    // The frames of the first window (and a little: the ring grows by doubling) are kept.
    CHECK(q.frames() + refused == uint64_t(8 * rate));
    CHECK(q.frames() >= size_t(kRecordWindowSeconds * rate));
    CHECK(refused > 0);
    CHECK(q.capacity_bytes() < size_t(4) * size_t(kRecordWindowSeconds * rate) * 1600);
}

TEST_CASE("tap set: a growing tap holds the record window of its stream; a fixed one keeps its size") {
    TapSet<TimedFrame> taps;
    const int growing = taps.open(3, 16, true);
    const int fixed = taps.open(3, 16);
    const int rate = 240;
    const int frames = int((kRecordWindowSeconds - 0.25) * rate);
    for (int f = 0; f < frames; ++f) {
        taps.push(3, [&](TimedFrame& slot) {
            slot.receive_ns = int64_t(f) * kNs / rate;
            slot.index = uint32_t(f);
        });
    }
    CHECK(taps.overflows(growing) == 0);
    CHECK(taps.pending(growing) == size_t(frames));
    CHECK(taps.overflows(fixed) == uint64_t(frames - 16));
    for (int f = 0; f < frames; ++f) {
        const TimedFrame* got = taps.next(growing);
        REQUIRE(got != nullptr);
        REQUIRE(got->index == uint32_t(f));
    }
    // Past the window the growing tap overwrites its oldest, counted.
    const int more = int(3 * rate * kRecordWindowSeconds);
    for (int f = frames; f < frames + more; ++f) {
        taps.push(3, [&](TimedFrame& slot) {
            slot.receive_ns = int64_t(f) * kNs / rate;
            slot.index = uint32_t(f);
        });
    }
    CHECK(taps.overflows(growing) + taps.pending(growing) == size_t(more));
    CHECK(taps.overflows(growing) > 0);
}

TEST_CASE("record window: 16 performers at 240 Hz, a reader stalled for 1.5 s loses no frame") {
    ReceiverConfig rc;
    rc.transport = Transport::Simulated;
    SimulatorConfig sim;
    sim.rate_hz = 240;
    sim.avatar_count = 16;
    rc.source = simulated_source(sim);
    rc.enable_record_queue = true;
    rc.record_queue_capacity = 256; // far below 1.5 s of 3,840 frames a second
    Receiver rx;
    std::string err;
    REQUIRE_MESSAGE(rx.start(rc, &err), err);
    PerformerFeed feed;
    REQUIRE(test::wait_until([&] { return rx.recorded_pending() > 0; }, 5000));
    feed.drain(rx);
    const int tap = feed.open_tap(5);
    uint32_t last = 0;
    uint64_t frames = 0, gaps = 0;
    auto read = [&] {
        feed.drain(rx);
        while (const PerformerFrame* f = feed.next(tap)) {
            if (frames > 0 && f->frame_index != last + 1) {
                ++gaps;
            }
            last = f->frame_index;
            ++frames;
        }
    };
    for (int i = 0; i < 20; ++i) {
        read();
        std::this_thread::sleep_for(std::chrono::milliseconds(16));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1500)); // the main thread is busy
    read();
    rx.stop();
    read();
    const ReceiverStats stats = rx.stats();
    MESSAGE(frames << " frames of avatar 5 read, " << gaps << " gaps, " << stats.record_overflows
                   << " record queue overflows, tap overflows " << feed.tap_overflows(tap));
    CHECK(frames > 0); // how many depends on the machine (TSan slows the simulator); none may be lost
    CHECK(gaps == 0);
    CHECK(stats.record_overflows == 0);
    CHECK(feed.tap_overflows(tap) == 0);
}
