// Steady-state frames make no heap allocation. This file replaces the global operator new for
// the whole test runner with one that counts while a window is open; the window covers the
// receive path only (network threads running, the main thread reading mailboxes).
#include "core/net/receiver.h"
#include "core/sim/sim_server.h"
#include "net_test_util.h"

#include <atomic>
#include <cstdlib>
#include <doctest/doctest.h>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<uint64_t> g_allocations{0};

void* counted_alloc(std::size_t size) {
    if (g_counting.load(std::memory_order_relaxed)) {
        g_allocations.fetch_add(1, std::memory_order_relaxed);
    }
    void* p = std::malloc(size ? size : 1);
    if (!p) {
        std::abort();
    }
    return p;
}

void* counted_aligned_alloc(std::size_t size, std::align_val_t align) {
    if (g_counting.load(std::memory_order_relaxed)) {
        g_allocations.fetch_add(1, std::memory_order_relaxed);
    }
    std::size_t a = std::size_t(align);
    void* p = std::aligned_alloc(a, (size + a - 1) / a * a);
    if (!p) {
        std::abort();
    }
    return p;
}
} // namespace

void* operator new(std::size_t size) {
    return counted_alloc(size);
}
void* operator new[](std::size_t size) {
    return counted_alloc(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
    return counted_alloc(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
    return counted_alloc(size);
}
void* operator new(std::size_t size, std::align_val_t a) {
    return counted_aligned_alloc(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
    return counted_aligned_alloc(size, a);
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete[](void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
    std::free(p);
}

using namespace axis;
using axis::test::wait_until;

namespace {

// Opens the counting window for `ms` while the main thread keeps reading like a game loop.
uint64_t allocations_during(Receiver& rx, int avatars, int ms, uint64_t& frames_seen) {
    auto bvh = std::make_unique<BvhFrame>();
    auto calc = std::make_unique<CalcFrame>();
    ReceiverEvent ev;
    const uint64_t before = rx.stats().frames;
    g_allocations.store(0);
    g_counting.store(true);
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < until) {
        for (int a = 0; a < avatars; ++a) {
            rx.latest_bvh(uint32_t(a), *bvh);
            rx.latest_calc(uint32_t(a), *calc);
        }
        while (rx.poll_event(ev)) {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    g_counting.store(false);
    frames_seen = rx.stats().frames - before;
    return g_allocations.load();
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
    g_allocations.store(0);
    g_counting.store(true);
    auto* p = new int(3);
    g_counting.store(false);
    delete p;
    CHECK(g_allocations.load() == 1);
}

TEST_CASE("no heap allocation per frame in steady state") {
    const SimPacketKind kinds[] = {SimPacketKind::BvhB, SimPacketKind::String, SimPacketKind::Calc};
    SUBCASE("simulated transport") {
        for (SimPacketKind kind : kinds) {
            CAPTURE(int(kind));
            ReceiverConfig rc;
            rc.transport = Transport::Simulated;
            rc.sim = sim(kind);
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
