// The pipeline between framer and consumers, driven directly with bytes built by the encoders:
// avatar appearance and loss, gap counting, resync attribution, limits and overflow reporting.
#include "core/net/frame_pipeline.h"
#include "core/net/receiver.h"
#include "core/net/socket.h"
#include "core/protocol/bone_table.h"
#include "core/protocol/encoder.h"
#include "net/net_test_util.h"

#include <doctest/doctest.h>
#include <iterator>
#include <vector>

using namespace axis;
using axis::test::bvh_bytes;
using axis::test::calc_bytes;
using axis::test::wait_until;

namespace {

constexpr int64_t kMs = 1000000;

std::vector<ReceiverEvent> drain(FramePipeline& p) {
    std::vector<ReceiverEvent> out;
    ReceiverEvent ev;
    while (p.poll_event(ev)) {
        out.push_back(ev);
    }
    return out;
}

} // namespace

TEST_CASE("pipeline: avatars appear on their first frame and are lost after the stale timeout") {
    FramePipeline p;
    PipelineOptions o;
    o.stale_timeout_ms = 1000;
    p.reset(o);
    Framer framer;
    int64_t t = 1000 * kMs;
    auto a = bvh_bytes(0, 1, "alice"), b = bvh_bytes(7, 1, "bob");
    p.feed(framer, a.data(), a.size(), t);
    p.feed(framer, b.data(), b.size(), t);
    auto events = drain(p);
    REQUIRE(events.size() == 2);
    CHECK(events[0].type == ReceiverEventType::AvatarAdded);
    CHECK(events[0].avatar_name.view() == "alice");
    CHECK(events[1].avatar_index == 7);
    CHECK(p.find_avatar("bob") == 7);

    // Alice keeps streaming, Bob goes quiet.
    for (int i = 2; i <= 12; ++i) {
        t += 100 * kMs;
        auto f = bvh_bytes(0, uint32_t(i), "alice");
        p.feed(framer, f.data(), f.size(), t);
        p.tick(t);
    }
    events = drain(p);
    REQUIRE(events.size() == 1);
    CHECK(events[0].type == ReceiverEventType::AvatarLost);
    CHECK(events[0].avatar_index == 7);
    AvatarInfo info;
    REQUIRE(p.avatar(7, info));
    CHECK_FALSE(info.active);
    REQUIRE(p.avatar(0, info));
    CHECK(info.active);
    CHECK(info.stats.frames == 12);
    CHECK(info.stats.motion.fps == doctest::Approx(10).epsilon(0.15));

    // Bob comes back: added again.
    auto back = bvh_bytes(7, 2, "bob");
    p.feed(framer, back.data(), back.size(), t);
    events = drain(p);
    REQUIRE(events.size() == 1);
    CHECK(events[0].type == ReceiverEventType::AvatarAdded);
    std::vector<AvatarInfo> all;
    p.avatars(all);
    CHECK(all.size() == 2);
}

TEST_CASE("pipeline: frame_index gaps count as missing frames; a restart does not") {
    FramePipeline p;
    p.reset(PipelineOptions{});
    Framer framer;
    const uint32_t indices[] = {10, 11, 14, 15, 20, 3, 4};
    int64_t t = 0;
    for (uint32_t i : indices) {
        auto f = bvh_bytes(0, i, "a");
        p.feed(framer, f.data(), f.size(), t += 4 * kMs);
    }
    AvatarInfo info;
    REQUIRE(p.avatar(0, info));
    CHECK(info.stats.motion.frames_missing == 2 + 4);
    CHECK(info.stats.motion.last_frame_index == 4);
    CHECK(info.stats.bytes == 7 * 1480);
    CHECK(info.stats.motion.jitter_ms == doctest::Approx(0));
    BvhFrame latest;
    FrameInfo fi;
    REQUIRE(p.latest_bvh(0, latest, &fi));
    CHECK(latest.frame_index == 4);
    CHECK(fi.sequence == 7);
    CHECK(fi.receive_ns == t);
}

TEST_CASE("pipeline: garbage before a frame is a resync of that avatar, and nothing good is lost") {
    FramePipeline p;
    p.reset(PipelineOptions{});
    Framer framer;
    std::vector<uint8_t> stream = bvh_bytes(0, 1, "a");
    const uint8_t junk[] = {0x12, 0xff, 0xdd, 0x00, 0x99, 0x42, 0x42};
    stream.insert(stream.end(), junk, junk + sizeof junk);
    auto second = bvh_bytes(1, 1, "b");
    stream.insert(stream.end(), second.begin(), second.end());
    p.feed(framer, stream.data(), stream.size(), 1);
    AvatarInfo a, b;
    REQUIRE(p.avatar(0, a));
    REQUIRE(p.avatar(1, b));
    CHECK(a.stats.resyncs == 0);
    CHECK(b.stats.resyncs >= 1);
    CHECK(p.stats().resyncs == b.stats.resyncs);
    CHECK(p.stats().bytes_skipped == sizeof junk);
    CHECK(p.stats().frames == 2);
}

TEST_CASE("pipeline: avatars beyond max_avatars are counted, and a full record queue says so") {
    FramePipeline p;
    PipelineOptions o;
    o.max_avatars = 2;
    o.record_frames = 1;
    p.reset(o);
    Framer framer;
    for (uint32_t a = 0; a < 3; ++a) {
        auto f = bvh_bytes(a, 1, "x");
        p.feed(framer, f.data(), f.size(), 5 * kMs);
    }
    for (uint32_t i = 2; i < 200; ++i) {
        auto f = bvh_bytes(0, i, "x");
        // 100 ms apart: past the record window (5 s) the queue refuses frames.
        p.feed(framer, f.data(), f.size(), 5 * kMs + int64_t(i) * 100 * kMs);
    }
    ReceiverStats st = p.stats();
    CHECK(st.avatars_dropped == 1);
    CHECK(st.record_overflows > 0);
    CHECK(st.record_overflows + p.recorded_pending() == 200); // every frame of the 2 kept avatars
    bool reported = false;
    for (const ReceiverEvent& ev : drain(p)) {
        reported |= ev.type == ReceiverEventType::Error && ev.message_view().find("record queue full") == 0;
    }
    CHECK(reported);
    AnyFrame f;
    FrameInfo fi;
    REQUIRE(p.pop_recorded(f, &fi));
    CHECK(f.kind == FrameKind::Bvh);
    CHECK(f.bvh.values[0] == 1.5f);
}

TEST_CASE("udp: two senders interleave halves of split frames; each is reassembled from its own datagrams") {
    ReceiverConfig rc = test::udp_loopback_config();
    Receiver rx;
    REQUIRE(rx.start(rc));
    const Endpoint to{0x7f000001, rx.bound_port()};
    Socket s1, s2;
    REQUIRE(s1.open(Socket::Type::Udp));
    REQUIRE(s2.open(Socket::Type::Udp));
    constexpr int kFrames = 20;
    for (int i = 0; i < kFrames; ++i) {
        auto a = bvh_bytes(0, uint32_t(i), "first", 1000.0f);
        auto b = bvh_bytes(1, uint32_t(i), "second", -1000.0f);
        REQUIRE(s1.send_to(a.data(), 1024, to) == 1024);
        REQUIRE(s2.send_to(b.data(), 1024, to) == 1024);
        REQUIRE(s1.send_to(a.data() + 1024, a.size() - 1024, to) == long(a.size() - 1024));
        // Two whole frames in one datagram work as well.
        std::vector<uint8_t> rest(b.begin() + 1024, b.end());
        if (i == kFrames - 1) {
            auto extra = bvh_bytes(1, uint32_t(i + 1), "second", -1000.0f);
            rest.insert(rest.end(), extra.begin(), extra.end());
        }
        REQUIRE(s2.send_to(rest.data(), rest.size(), to) == long(rest.size()));
    }
    REQUIRE(wait_until([&] { return rx.recorded_pending() >= 2 * kFrames + 1; }, 5000));
    AnyFrame f;
    int good = 0;
    while (rx.pop_recorded(f)) {
        float base = f.avatar_index() == 0 ? 1000.0f : -1000.0f;
        bool ok = true;
        for (int i = 0; i < f.bvh.data_count; ++i) {
            ok &= f.bvh.values[size_t(i)] == base + float(i);
        }
        good += ok;
    }
    CHECK(good == 2 * kFrames + 1);
    CHECK(rx.stats().resyncs == 0);
    AvatarInfo info;
    REQUIRE(rx.avatar(1, info));
    CHECK(info.stats.motion.frames_missing == 0);
}

TEST_CASE("pipeline: after 32 fake avatar indices a real avatar still gets a slot") {
    FramePipeline p;
    PipelineOptions o;
    o.max_avatars = 32;
    o.record_frames = 1024;
    p.reset(o);
    Framer framer;
    // 32 fake indices, one frame each, take every slot.
    for (uint32_t a = 0; a < 32; ++a) {
        auto f = bvh_bytes(1000 + a, 1, "fake");
        p.feed(framer, f.data(), f.size(), 10 * kMs);
    }
    drain(p);
    // The real avatar streams at 240 Hz from right after the fakes.
    int kept = 0;
    for (uint32_t i = 0; i < 300; ++i) {
        auto f = bvh_bytes(7, i, "real", 2.5f);
        const int64_t now = 11 * kMs + int64_t(i) * 4166667;
        p.feed(framer, f.data(), f.size(), now);
        p.tick(now);
    }
    AnyFrame frame;
    FrameInfo fi;
    while (p.pop_recorded(frame, &fi)) {
        kept += fi.avatar_index == 7;
    }
    const ReceiverStats st = p.stats();
    MESSAGE("real avatar: " << kept << " of 300 frames kept, " << st.avatars_dropped
                            << " dropped while every fake was still fresh");
    CHECK(kept + int(st.avatars_dropped) == 300);
    CHECK(kept >= 270); // only the frames of the first 100 ms may find every slot busy
    CHECK(st.avatar_slots_reused == 1);
    AvatarInfo info;
    REQUIRE(p.avatar(7, info));
    CHECK(info.active);
    CHECK(info.name.view() == "real");
    CHECK(info.stats.frames == uint64_t(kept));
    CHECK(info.stats.motion.frames_missing == 0); // the slot's old frame counters were not inherited
    BvhFrame latest;
    REQUIRE(p.latest_bvh(7, latest, nullptr));
    CHECK(latest.values[0] == 2.5f);
    // The fake that gave up its slot is reported lost and is no longer listed.
    bool lost = false;
    for (const ReceiverEvent& ev : drain(p)) {
        lost |= ev.type == ReceiverEventType::AvatarLost && ev.avatar_index >= 1000;
    }
    CHECK(lost);
    std::vector<AvatarInfo> all;
    p.avatars(all);
    CHECK(all.size() == 32);
    // A streaming avatar is never displaced: 32 new indices take the 31 silent slots, and the
    // last one, finding every slot fresh, is dropped.
    auto r = bvh_bytes(7, 400, "real");
    p.feed(framer, r.data(), r.size(), 2000 * kMs);
    const uint64_t dropped = p.stats().avatars_dropped;
    for (uint32_t a = 0; a < 32; ++a) {
        auto f = bvh_bytes(2000 + a, 1, "late");
        p.feed(framer, f.data(), f.size(), 2000 * kMs + 1);
    }
    CHECK(p.stats().avatars_dropped == dropped + 1);
    REQUIRE(p.avatar(7, info));
    CHECK(info.active);
}

TEST_CASE("udp: a real avatar after 32 fake avatar indices is received live") {
    Receiver rx;
    REQUIRE(rx.start(test::udp_loopback_config()));
    const Endpoint to{0x7f000001, rx.bound_port()};
    Socket s;
    REQUIRE(s.open(Socket::Type::Udp));
    for (uint32_t a = 0; a < 32; ++a) {
        auto f = bvh_bytes(1000 + a, 1, "fake");
        REQUIRE(s.send_to(f.data(), f.size(), to) == long(f.size()));
    }
    REQUIRE(wait_until([&] { return rx.stats().frames == 32; }, 5000));
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    for (uint32_t i = 0; i < 300; ++i) {
        auto f = bvh_bytes(7, i, "real");
        REQUIRE(s.send_to(f.data(), f.size(), to) == long(f.size()));
        if (i % 50 == 49) {
            REQUIRE(wait_until([&] { return rx.stats().frames == 33 + i; }, 5000));
        }
    }
    REQUIRE(wait_until([&] { return rx.stats().frames == 332; }, 5000));
    AvatarInfo info;
    REQUIRE(rx.avatar(7, info));
    CHECK(info.stats.frames == 300);
    CHECK(rx.stats().avatars_dropped == 0);
    rx.stop();
}

// Axis Studio with both broadcasts on: a Calc frame right after each BVH frame of the same avatar.
// Each kind is a stream of its own: a 50 Hz avatar reads 50 fps and 50 calc fps, not 100; the
// interleaving is no jitter; each kind's frame_index gaps are its own.
TEST_CASE("pipeline: BVH and Calc of one avatar are counted as two streams") {
    constexpr int kRate = 50;
    constexpr int64_t kPeriod = 1000 * kMs / kRate;
    constexpr int64_t kCalcDelay = 1 * kMs; // how long after its BVH frame the Calc frame arrives
    constexpr uint32_t kFrames = 3 * kRate + 1;
    FramePipeline p;
    p.reset(PipelineOptions{});
    Framer framer;
    const int64_t t0 = 500 * kMs;
    for (uint32_t i = 0; i < kFrames; ++i) {
        const int64_t t = t0 + int64_t(i) * kPeriod;
        auto b = bvh_bytes(0, 100 + i, "a");
        auto c = calc_bytes(0, 100 + i, "a");
        p.feed(framer, b.data(), b.size(), t);
        p.feed(framer, c.data(), c.size(), t + kCalcDelay);
    }
    AvatarInfo info;
    REQUIRE(p.avatar(0, info));
    const AvatarStats& st = info.stats;
    CHECK(st.frames == 2 * kFrames);
    CHECK(st.motion.frames == kFrames);
    CHECK(st.calc.frames == kFrames);
    // The last window of each stream closed on a frame exactly a second after its start.
    CHECK(st.motion.fps == doctest::Approx(kRate));
    CHECK(st.calc.fps == doctest::Approx(kRate));
    CHECK(st.motion.frames_missing == 0);
    CHECK(st.calc.frames_missing == 0);
    CHECK(st.motion.jitter_ms == doctest::Approx(0));
    CHECK(st.calc.jitter_ms == doctest::Approx(0));
    CHECK(st.motion.last_frame_index == 100 + kFrames - 1);
    CHECK(st.calc.last_frame_index == 100 + kFrames - 1);
    CHECK(info.last_kind == FrameKind::Calc);

    // The Calc broadcast is switched off, BVH goes on: within two windows calc_fps reads 0.
    const int64_t t_end = t0 + int64_t(kFrames - 1) * kPeriod;
    for (uint32_t i = 1; i <= 2 * kRate; ++i) {
        const int64_t t = t_end + int64_t(i) * kPeriod;
        auto b = bvh_bytes(0, 100 + kFrames - 1 + i, "a");
        p.feed(framer, b.data(), b.size(), t);
        p.tick(t);
    }
    REQUIRE(p.avatar(0, info));
    CHECK(info.active);
    CHECK(info.stats.calc.fps == 0);
    CHECK(info.stats.motion.fps == doctest::Approx(kRate).epsilon(1.0 / kRate));
    CHECK(info.stats.calc.frames == kFrames);
}

TEST_CASE("pipeline: frame_index gaps are counted per kind, BVH and Calc interleaved") {
    FramePipeline p;
    p.reset(PipelineOptions{});
    Framer framer;
    // BVH misses frame 3; Calc misses 2 and 5. Interleaved, a shared counter would see gaps on
    // every Calc frame after a BVH frame of another number, and none of these.
    const uint32_t bvh[] = {1, 2, 4, 5, 6};
    const uint32_t calc[] = {1, 3, 4, 6};
    auto gaps = [](const uint32_t* first, const uint32_t* last) {
        uint64_t n = 0;
        for (const uint32_t* i = first + 1; i < last; ++i) {
            n += *i - *(i - 1) - 1;
        }
        return n;
    };
    const uint64_t bvh_missing = gaps(std::begin(bvh), std::end(bvh));
    const uint64_t calc_missing = gaps(std::begin(calc), std::end(calc));
    REQUIRE(bvh_missing != calc_missing); // so that a mix-up shows
    int64_t t = 0;
    for (size_t i = 0, j = 0; i < std::size(bvh) || j < std::size(calc);) {
        if (i < std::size(bvh)) {
            auto f = bvh_bytes(0, bvh[i++], "a");
            p.feed(framer, f.data(), f.size(), t += 8 * kMs);
        }
        if (j < std::size(calc)) {
            auto f = calc_bytes(0, calc[j++], "a");
            p.feed(framer, f.data(), f.size(), t += 8 * kMs);
        }
    }
    AvatarInfo info;
    REQUIRE(p.avatar(0, info));
    CHECK(info.stats.motion.frames_missing == bvh_missing);
    CHECK(info.stats.calc.frames_missing == calc_missing);
    CHECK(info.stats.motion.last_frame_index == bvh[std::size(bvh) - 1]);
    CHECK(info.stats.calc.last_frame_index == calc[std::size(calc) - 1]);
}
