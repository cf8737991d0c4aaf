// Real sockets on 127.0.0.1: the simulator server sends, the receiver decodes, and every frame
// must arrive equal to what the simulator encoded, for every packet kind and 3 avatars at once.
#include "core/net/receiver.h"
#include "core/sim/sim_server.h"
#include "core/sim/simulated_source.h"
#include "core/sim/simulator.h"
#include "net/net_test_util.h"

#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <map>
#include <vector>

using namespace axis;
using axis::test::wait_until;

namespace {

constexpr int kAvatars = 3;
constexpr uint64_t kBatches = 30;

struct Variant {
    const char* name;
    SimPacketKind kind;
    bool with_disp, with_ref;
    RotationOrder order;
};

const Variant kVariants[] = {
    {"bvh gen B, disp", SimPacketKind::BvhB, true, false, RotationOrder::YXZ},
    {"bvh gen B, no disp, reference, ZXY", SimPacketKind::BvhB, false, true, RotationOrder::ZXY},
    {"bvh gen A, disp, reference", SimPacketKind::BvhA, true, true, RotationOrder::YXZ},
    {"bvh gen A, no disp, XZY", SimPacketKind::BvhA, false, false, RotationOrder::XZY},
    {"string, disp", SimPacketKind::String, true, false, RotationOrder::YXZ},
    {"string, no disp, reference", SimPacketKind::String, false, true, RotationOrder::ZYX},
    {"calc", SimPacketKind::Calc, true, false, RotationOrder::YXZ},
};

SimulatorConfig sim_config(const Variant& v) {
    SimulatorConfig s;
    s.kind = v.kind;
    s.rate_hz = 240;
    s.avatar_count = kAvatars;
    s.avatar_names = {"演员一", "Performer_B", "x"};
    s.with_disp = v.with_disp;
    s.with_ref = v.with_ref;
    s.rotation_order = v.order;
    s.first_frame_index = 1000;
    return s;
}

// Pops every recorded frame and checks it against the simulator's own frames, tick by tick.
// `exact`: the sender stopped after kBatches; otherwise (an endless source) the receiver must be
// stopped first and at least kBatches per avatar are expected.
void check_all_frames(Receiver& rx, const SimulatorConfig& sc, bool exact = true) {
    REQUIRE(wait_until([&] { return rx.recorded_pending() >= kAvatars * kBatches; }, 10000));
    Simulator reference;
    REQUIRE(reference.open(sc));
    std::map<uint32_t, uint64_t> next_tick;
    auto frame = std::make_unique<AnyFrame>();
    auto expected_bvh = std::make_unique<BvhFrame>();
    auto expected_calc = std::make_unique<CalcFrame>();
    FrameInfo info;
    int checked = 0, mismatched = 0;
    std::string why;
    while (rx.pop_recorded(*frame, &info)) {
        REQUIRE(frame->avatar_index() < uint32_t(kAvatars));
        uint64_t tick = next_tick[frame->avatar_index()]++;
        bool same;
        if (sc.kind == SimPacketKind::Calc) {
            REQUIRE(frame->kind == FrameKind::Calc);
            reference.calc_frame(int(frame->avatar_index()), tick, *expected_calc);
            same = test::same_calc(frame->calc, *expected_calc, &why);
        } else {
            REQUIRE(frame->kind ==
                    (sc.kind == SimPacketKind::String ? FrameKind::BvhString : FrameKind::Bvh));
            reference.bvh_frame(int(frame->avatar_index()), tick, *expected_bvh);
            same = test::same_bvh(frame->bvh, *expected_bvh, &why);
        }
        if (!same) {
            ++mismatched;
            MESSAGE("avatar " << frame->avatar_index() << " tick " << tick << " differs: " << why);
        }
        ++checked;
    }
    CHECK(mismatched == 0);
    if (exact) {
        CHECK(checked == int(kAvatars * kBatches));
    } else {
        CHECK(checked >= int(kAvatars * kBatches));
    }
    for (int a = 0; a < kAvatars; ++a) {
        AvatarInfo ai;
        REQUIRE(rx.avatar(uint32_t(a), ai));
        CHECK(ai.name.view() == reference.avatar_name(a));
        CHECK(ai.stats.frames == next_tick[uint32_t(a)]);
        // Every frame counts in the stream of its kind, and only there.
        const bool calc = sc.kind == SimPacketKind::Calc;
        CHECK((calc ? ai.stats.calc : ai.stats.motion).frames == next_tick[uint32_t(a)]);
        CHECK((calc ? ai.stats.motion : ai.stats.calc).frames == 0);
        CHECK(ai.stats.motion.frames_missing == 0);
        CHECK(ai.stats.calc.frames_missing == 0);
        if (exact) {
            CHECK(next_tick[uint32_t(a)] == kBatches);
        }
    }
    // The mailbox holds the newest frame of every avatar.
    for (int a = 0; a < kAvatars; ++a) {
        if (sc.kind == SimPacketKind::Calc) {
            auto latest = std::make_unique<CalcFrame>();
            REQUIRE(rx.latest_calc(uint32_t(a), *latest));
            reference.calc_frame(a, next_tick[uint32_t(a)] - 1, *expected_calc);
            CHECK(test::same_calc(*latest, *expected_calc, &why));
        } else {
            auto latest = std::make_unique<BvhFrame>();
            REQUIRE(rx.latest_bvh(uint32_t(a), *latest));
            reference.bvh_frame(a, next_tick[uint32_t(a)] - 1, *expected_bvh);
            CHECK(test::same_bvh(*latest, *expected_bvh, &why));
        }
    }
    CHECK(rx.stats().decode_errors == 0);
}

} // namespace

TEST_CASE("loopback TCP: every value of every packet kind arrives equal, 3 avatars") {
    for (const Variant& v : kVariants) {
        SUBCASE(v.name) {
            SimServerConfig sc;
            sc.sim = sim_config(v);
            sc.tcp_port = 0;
            sc.max_batches = kBatches;
            sc.wait_for_clients = 1;
            SimServer server;
            std::string error;
            REQUIRE_MESSAGE(server.start(sc, &error), error);
            ReceiverConfig rc;
            rc.transport = Transport::Tcp;
            rc.port = server.tcp_port();
            rc.enable_record_queue = true;
            Receiver rx;
            REQUIRE_MESSAGE(rx.start(rc, &error), error);
            check_all_frames(rx, sc.sim);
            ReceiverEvent ev;
            bool connected = false;
            int added = 0;
            while (rx.poll_event(ev)) {
                connected |= ev.type == ReceiverEventType::Connected;
                added += ev.type == ReceiverEventType::AvatarAdded;
            }
            CHECK(connected);
            CHECK(added == kAvatars);
            rx.stop();
            server.stop();
        }
    }
}

TEST_CASE("loopback UDP: every value of every packet kind arrives equal, 3 avatars") {
    for (const Variant& v : kVariants) {
        SUBCASE(v.name) {
            ReceiverConfig rc;
            rc.transport = Transport::Udp;
            rc.host = "127.0.0.1";
            rc.port = 0;
            rc.enable_record_queue = true;
            Receiver rx;
            std::string error;
            REQUIRE_MESSAGE(rx.start(rc, &error), error);
            REQUIRE(rx.bound_port() != 0);
            SimServerConfig sc;
            sc.sim = sim_config(v);
            sc.tcp = false;
            sc.udp = true;
            sc.udp_host = "127.0.0.1";
            sc.udp_port = rx.bound_port();
            sc.max_batches = kBatches;
            SimServer server;
            REQUIRE_MESSAGE(server.start(sc, &error), error);
            check_all_frames(rx, sc.sim);
            rx.stop();
            server.stop();
        }
    }
}

TEST_CASE("loopback UDP: frames split at 1024 bytes (Axis Neuron on macOS) are reassembled") {
    ReceiverConfig rc = test::udp_loopback_config();
    Receiver rx;
    std::string error;
    REQUIRE_MESSAGE(rx.start(rc, &error), error);
    SimServerConfig sc;
    sc.sim = sim_config(kVariants[0]);
    sc.tcp = false;
    sc.udp = true;
    sc.udp_port = rx.bound_port();
    sc.udp_split = 1024;
    sc.max_batches = kBatches;
    SimServer server;
    REQUIRE_MESSAGE(server.start(sc, &error), error);
    check_all_frames(rx, sc.sim);
    CHECK(rx.stats().resyncs == 0);
}

TEST_CASE("simulated transport: the in-process simulator feeds the same pipeline, no socket") {
    ReceiverConfig rc;
    rc.transport = Transport::Simulated;
    const SimulatorConfig sim = sim_config(kVariants[1]);
    rc.source = simulated_source(sim);
    rc.enable_record_queue = true;
    Receiver rx;
    std::string error;
    REQUIRE_MESSAGE(rx.start(rc, &error), error);
    CHECK(rx.connected());
    REQUIRE(wait_until([&] { return rx.recorded_pending() >= kAvatars * kBatches; }, 10000));
    rx.stop(); // the procedural source never ends: freeze what arrived
    check_all_frames(rx, sim, false);
    CHECK(rx.find_avatar("Performer_B") == 1);
    CHECK(rx.find_avatar("nobody") == -1);
}

TEST_CASE("loopback TCP: one simulator server streams to several clients at once") {
    SimServerConfig sc;
    sc.sim = sim_config(kVariants[0]);
    sc.tcp_port = 0;
    sc.max_batches = kBatches;
    sc.wait_for_clients = 3;
    SimServer server;
    std::string error;
    REQUIRE_MESSAGE(server.start(sc, &error), error);
    ReceiverConfig rc;
    rc.port = server.tcp_port();
    rc.enable_record_queue = true;
    Receiver clients[3];
    for (Receiver& rx : clients) {
        REQUIRE(rx.start(rc, &error));
    }
    for (Receiver& rx : clients) {
        check_all_frames(rx, sc.sim);
    }
    CHECK(server.wait_finished(5000));
}

namespace {

// What a stream's fps may read if its frames were sent at `rate` Hz. The receiver's fps windows
// run from one frame to another, W >= 1 s apart, so frames in a window - rate W is a difference
// of (n - rate t_n) between two of its frames' receive times t_n: at most D, the spread of
// (n - rate t_n), which measures how far the arrivals strayed from a steady rate (send and
// scheduling delays), taken from what arrived. So |fps - rate| <= D / W <= D.
double fps_tolerance(const std::vector<int64_t>& receive_ns, double rate) {
    double lo = 0, hi = 0;
    for (size_t n = 0; n < receive_ns.size(); ++n) {
        const double u = double(n) - rate * double(receive_ns[n] - receive_ns[0]) / 1e9;
        lo = std::min(lo, u);
        hi = std::max(hi, u);
    }
    return hi - lo + 1e-6; // + rounding
}

// The jitter estimate is a running average of |interval difference|: never above the largest one.
double max_interval_change_ms(const std::vector<int64_t>& receive_ns) {
    double most = 0;
    for (size_t n = 2; n < receive_ns.size(); ++n) {
        const int64_t a = receive_ns[n - 1] - receive_ns[n - 2], b = receive_ns[n] - receive_ns[n - 1];
        most = std::max(most, std::fabs(double(b - a)) / 1e6);
    }
    return most;
}

} // namespace

TEST_CASE("loopback TCP: BVH + Calc at N Hz read N fps and N calc fps, not 2N") {
    SimServerConfig sc;
    sc.sim.rate_hz = 60;
    sc.sim.with_calc = true;
    sc.wait_for_clients = 1;
    SimServer server;
    Receiver rx;
    std::string error;
    REQUIRE_MESSAGE(test::start_tcp_pair(sc, server, rx, error), error);
    const double rate = sc.sim.rate_hz;
    // Two full fps windows of both kinds, then the figures while the stream runs.
    const size_t two_windows = size_t(2 * 2.5 * rate);
    REQUIRE(wait_until([&] { return rx.recorded_pending() >= two_windows; }, 20000));
    AvatarInfo live;
    REQUIRE(rx.avatar(0, live));
    rx.stop();
    server.stop();
    AvatarInfo final_info;
    REQUIRE(rx.avatar(0, final_info));
    CHECK(rx.stats().record_overflows == 0);

    std::vector<int64_t> motion_ns, calc_ns;
    auto frame = std::make_unique<AnyFrame>();
    FrameInfo info;
    while (rx.pop_recorded(*frame, &info)) {
        (is_calc_kind(info.kind) ? calc_ns : motion_ns).push_back(info.receive_ns);
    }
    const double motion_tol = fps_tolerance(motion_ns, rate), calc_tol = fps_tolerance(calc_ns, rate);
    MESSAGE("fps " << live.stats.motion.fps << " (+-" << motion_tol << "), calc fps " << live.stats.calc.fps
                   << " (+-" << calc_tol << "), jitter " << final_info.stats.motion.jitter_ms << " / "
                   << final_info.stats.calc.jitter_ms << " ms");
    CHECK(std::fabs(live.stats.motion.fps - rate) <= motion_tol);
    CHECK(std::fabs(live.stats.calc.fps - rate) <= calc_tol);

    const AvatarStats& st = final_info.stats;
    CHECK(st.motion.frames == motion_ns.size());
    CHECK(st.calc.frames == calc_ns.size());
    CHECK(st.frames == motion_ns.size() + calc_ns.size());
    CHECK(st.motion.frames_missing == 0);
    CHECK(st.calc.frames_missing == 0);
    CHECK(st.motion.jitter_ms <= max_interval_change_ms(motion_ns) + 1e-9);
    CHECK(st.calc.jitter_ms <= max_interval_change_ms(calc_ns) + 1e-9);
}
