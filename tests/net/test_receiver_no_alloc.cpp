// Steady-state frames make no heap allocation. The runner's operator new counts every
// allocation (tests/support/alloc_counter.cpp); the counting window covers the receive path only:
// network threads running, the main thread reading mailboxes like a game loop.
#include "core/live/performer_feed.h"
#include "core/live/pose_hub.h"
#include "core/live/rig_table.h"
#include "core/net/receiver.h"
#include "core/protocol/bone_table.h"
#include "core/retarget/auto_map.h"
#include "core/sim/sim_server.h"
#include "core/sim/simulated_source.h"
#include "net/net_test_util.h"

#include "support/alloc_counter.h"

#include <doctest/doctest.h>

using namespace axis;
using axis::test::wait_until;

namespace {

// Opens the counting window for `ms` while the main thread keeps reading like a game loop.
struct NoConsumer {
    void operator()() const {}
};

template <class Consume = NoConsumer>
uint64_t allocations_during(Receiver& rx, int avatars, int ms, uint64_t& frames_seen, Consume consume = {}) {
    auto bvh = std::make_unique<BvhFrame>();
    auto calc = std::make_unique<CalcFrame>();
    ReceiverEvent ev;
    const uint64_t before = rx.stats().frames;
    test::AllocationScope scope;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < until) {
        for (int a = 0; a < avatars; ++a) {
            rx.latest_bvh(uint32_t(a), *bvh);
            rx.latest_calc(uint32_t(a), *calc);
        }
        while (rx.poll_event(ev)) {
        }
        consume();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const uint64_t allocations = scope.count();
    frames_seen = rx.stats().frames - before;
    return allocations;
}

void warm_up(Receiver& rx, int avatars) {
    AvatarInfo info;
    REQUIRE(
        wait_until([&] { return rx.avatar(uint32_t(avatars - 1), info) && info.stats.frames >= 60; }, 5000));
}

SimulatorConfig sim(SimPacketKind kind) {
    SimulatorConfig s;
    s.kind = kind;
    s.rate_hz = 240;
    s.avatar_count = 4;
    return s;
}

} // namespace

TEST_CASE("no heap allocation per frame: the counting operator new really counts") {
    test::AllocationScope scope;
    auto* p = new int(3);
    asm volatile("" : : "g"(p) : "memory"); // the allocation must really happen
    const uint64_t n = scope.count();
    delete p;
    CHECK(n == 1);
}

TEST_CASE("no heap allocation per frame in steady state") {
    const SimPacketKind kinds[] = {SimPacketKind::BvhB, SimPacketKind::String, SimPacketKind::Calc};
    SUBCASE("simulated transport") {
        for (SimPacketKind kind : kinds) {
            CAPTURE(int(kind));
            ReceiverConfig rc;
            rc.transport = Transport::Simulated;
            rc.source = simulated_source(sim(kind));
            Receiver rx;
            REQUIRE(rx.start(rc));
            warm_up(rx, 4);
            uint64_t frames = 0;
            uint64_t n = allocations_during(rx, 4, 300, frames);
            CHECK(frames > 100);
            CHECK(n == 0);
        }
    }
    SUBCASE("tcp loopback, simulator server in the same process") {
        for (SimPacketKind kind : kinds) {
            CAPTURE(int(kind));
            SimServerConfig sc;
            sc.sim = sim(kind);
            sc.tcp_port = 0;
            SimServer server;
            REQUIRE(server.start(sc));
            ReceiverConfig rc;
            rc.port = server.tcp_port();
            Receiver rx;
            REQUIRE(rx.start(rc));
            warm_up(rx, 4);
            uint64_t frames = 0;
            uint64_t n = allocations_during(rx, 4, 300, frames);
            CHECK(frames > 100);
            CHECK(n == 0);
        }
    }
    SUBCASE("udp loopback, record queue on") {
        for (SimPacketKind kind : kinds) {
            CAPTURE(int(kind));
            ReceiverConfig rc;
            rc.transport = Transport::Udp;
            rc.host = "127.0.0.1";
            rc.port = 0;
            rc.enable_record_queue = true;
            rc.record_queue_capacity = 100000;
            Receiver rx;
            REQUIRE(rx.start(rc));
            SimServerConfig sc;
            sc.sim = sim(kind);
            sc.tcp = false;
            sc.udp = true;
            sc.udp_port = rx.bound_port();
            SimServer server;
            REQUIRE(server.start(sc));
            warm_up(rx, 4);
            uint64_t frames = 0;
            uint64_t n = allocations_during(rx, 4, 300, frames);
            CHECK(frames > 100);
            CHECK(n == 0);
        }
    }
}

TEST_CASE("no heap allocation per frame with rigs retargeted on the receive thread") {
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    ReceiverConfig rc;
    rc.transport = Transport::Simulated;
    rc.source = simulated_source(sim(SimPacketKind::BvhB));
    auto table = std::make_shared<RigTable>();
    auto hub = std::make_shared<PoseHub>(skeleton, table);
    rc.observer = hub;
    Receiver rx;
    PerformerFeed feed; // the live poses, read as every modifier's fallback path reads them
    feed.set_hub(hub);
    // Two rigs per avatar, one with the filter on, both in Given mode with a given pose.
    TargetSkeleton target;
    for (int i = 0; i < kBoneCount; ++i) {
        BoneTransform rest;
        rest.position = skeleton.rest_offsets[size_t(i)];
        target.add_bone(std::string(bone_table(skeleton.kind).names[size_t(i)]), skeleton.parents[size_t(i)],
                        rest);
    }
    std::vector<int> rigs;
    for (uint32_t a = 0; a < 4; ++a) {
        for (int filtered = 0; filtered < 2; ++filtered) {
            auto job = std::make_shared<RigJob>();
            job->avatar = a;
            REQUIRE(job->retargeter.setup(skeleton, target, auto_map(skeleton.kind, target).mapping));
            job->undriven = UndrivenBones::Given;
            job->given.resize(target.size());
            job->filter_enabled = filtered == 1;
            rigs.push_back(table->open());
            table->set_job(rigs.back(), job, monotonic_ns());
        }
    }
    // The game loop takes each rig's newest pose (a rig nobody takes from goes idle).
    size_t posed = 0, live = 0;
    auto take = [&] {
        posed = 0;
        live = 0;
        for (int rig : rigs) {
            posed += table->latest(rig, monotonic_ns()) != nullptr ? 1 : 0;
        }
        for (int64_t a = 0; a < 4; ++a) {
            live += feed.latest(a) != nullptr ? 1 : 0;
        }
    };
    REQUIRE(rx.start(rc));
    REQUIRE(wait_until(
        [&] {
            take();
            return posed == rigs.size() && live == 4 && table->runs() >= 60 * rigs.size();
        },
        5000));
    const uint64_t runs_before = table->runs();
    uint64_t frames = 0;
    uint64_t n = allocations_during(rx, 4, 300, frames, take);
    CHECK(posed == rigs.size());
    CHECK(live == 4);
    CHECK(frames > 100);
    CHECK(table->runs() - runs_before >= 2 * frames - 16); // every frame, both rigs of its avatar
    CHECK(n == 0);
}
