// Connection life cycle on loopback: server restarts, refused and never-answering endpoints,
// and a stop() that returns promptly whatever the receiver is doing.
#include "core/net/receiver.h"
#include "core/net/socket.h"
#include "core/sim/sim_server.h"
#include "net/net_test_util.h"

#include <doctest/doctest.h>
#include <vector>

using namespace axis;
using axis::test::elapsed_ms;
using axis::test::wait_until;

namespace {

// A port on 127.0.0.1 where nothing listens: bind one, read it back, close it.
uint16_t free_port() {
    Socket s;
    REQUIRE(s.open(Socket::Type::Tcp));
    REQUIRE(s.bind(Endpoint{0x7f000001, 0}));
    return s.local_endpoint().port;
}

double timed_stop(Receiver& rx) {
    auto t0 = std::chrono::steady_clock::now();
    rx.stop();
    return elapsed_ms(t0);
}

SimServerConfig server_config(uint16_t port) {
    SimServerConfig sc;
    sc.sim.rate_hz = 120;
    sc.sim.avatar_count = 2;
    sc.tcp_port = port;
    return sc;
}

} // namespace

TEST_CASE("tcp: the server restarts mid-stream, the client reconnects and frames resume") {
    SimServer server;
    std::string error;
    REQUIRE_MESSAGE(server.start(server_config(0), &error), error);
    const uint16_t port = server.tcp_port();
    ReceiverConfig rc;
    rc.port = port;
    Receiver rx;
    REQUIRE(rx.start(rc, &error));
    AvatarInfo info;
    REQUIRE(wait_until([&] { return rx.avatar(1, info) && info.stats.frames >= 20; }, 5000));
    CHECK(rx.connected());

    server.stop();
    REQUIRE(wait_until([&] { return !rx.connected(); }, 5000));
    AvatarInfo before;
    REQUIRE(rx.avatar(1, before));

    // The same port again (SO_REUSEADDR); the receiver is retrying with backoff meanwhile.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    REQUIRE_MESSAGE(server.start(server_config(port), &error), error);
    auto t0 = std::chrono::steady_clock::now();
    REQUIRE(wait_until([&] { return rx.connected(); }, 5000));
    const double reconnect_ms = elapsed_ms(t0);
    MESSAGE("reconnected " << reconnect_ms << " ms after the server came back");
    // The issue asks for "connected again within 1 s"; the backoff is capped at 250 ms.
    CHECK(reconnect_ms < 1000);
    REQUIRE(wait_until([&] { return rx.avatar(1, info) && info.stats.frames >= before.stats.frames + 20; },
                       5000));

    int connected = 0, disconnected = 0;
    ReceiverEvent ev;
    while (rx.poll_event(ev)) {
        connected += ev.type == ReceiverEventType::Connected;
        disconnected += ev.type == ReceiverEventType::Disconnected;
    }
    CHECK(connected == 2);
    CHECK(disconnected == 1);
    CHECK(rx.stats().connects == 2);
    CHECK(timed_stop(rx) < 100);
}

TEST_CASE("tcp: nothing listens -> error events, retries, and stop() returns at once") {
    ReceiverConfig rc;
    rc.port = free_port();
    Receiver rx;
    std::string error;
    REQUIRE(rx.start(rc, &error));
    ReceiverEvent ev;
    bool got_error = false;
    REQUIRE(wait_until(
        [&] {
            while (rx.poll_event(ev)) {
                got_error |= ev.type == ReceiverEventType::Error &&
                             ev.message_view().find("connect") != std::string_view::npos;
            }
            return got_error;
        },
        3000));
    CHECK_FALSE(rx.connected());
    CHECK(rx.running());
    CHECK(timed_stop(rx) < 100);
    CHECK_FALSE(rx.running());
}

TEST_CASE("tcp: a blackholed endpoint (listener with a full backlog) -> stop() mid-connect returns at once") {
    // A listener that never accepts: once its backlog is full, further SYNs are dropped and a
    // connect stays "in progress" until its timeout, like an unreachable host.
    Socket listener;
    REQUIRE(listener.open(Socket::Type::Tcp));
    REQUIRE(listener.bind(Endpoint{0x7f000001, 0}));
    REQUIRE(listener.listen(0));
    const Endpoint target{0x7f000001, listener.local_endpoint().port};
    std::vector<Socket> fillers(8);
    for (Socket& s : fillers) {
        REQUIRE(s.open(Socket::Type::Tcp));
        s.connect(target);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));

    ReceiverConfig rc;
    rc.port = target.port;
    rc.connect_timeout_ms = 10000; // the connect would hang this long without the wake-up
    Receiver rx;
    std::string error;
    REQUIRE(rx.start(rc, &error));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    CHECK(timed_stop(rx) < 100);
    CHECK_FALSE(rx.running());
}

TEST_CASE("tcp: connect timeout reports an error and retries") {
    Socket listener;
    REQUIRE(listener.open(Socket::Type::Tcp));
    REQUIRE(listener.bind(Endpoint{0x7f000001, 0}));
    REQUIRE(listener.listen(0));
    const Endpoint target{0x7f000001, listener.local_endpoint().port};
    std::vector<Socket> fillers(8);
    for (Socket& s : fillers) {
        REQUIRE(s.open(Socket::Type::Tcp));
        s.connect(target);
    }
    ReceiverConfig rc;
    rc.port = target.port;
    rc.connect_timeout_ms = 50;
    Receiver rx;
    REQUIRE(rx.start(rc));
    ReceiverEvent ev;
    std::string text;
    // Either the timeout or a reset is reported, never a hang or a false "connected".
    REQUIRE(wait_until(
        [&] {
            while (rx.poll_event(ev)) {
                if (ev.type == ReceiverEventType::Error) {
                    text = std::string(ev.message_view());
                }
                CHECK(ev.type != ReceiverEventType::Connected);
            }
            return !text.empty();
        },
        3000));
    MESSAGE(text);
    CHECK(text.find("connect") != std::string::npos);
}

TEST_CASE("tcp: a silent server trips the inactivity timeout and the client reconnects") {
    Socket listener;
    REQUIRE(listener.open(Socket::Type::Tcp));
    REQUIRE(listener.bind(Endpoint{0x7f000001, 0}));
    REQUIRE(listener.listen(4));
    ReceiverConfig rc;
    rc.port = listener.local_endpoint().port;
    rc.inactivity_timeout_ms = 100;
    Receiver rx;
    REQUIRE(rx.start(rc));
    std::vector<Socket> accepted;
    // Accept without ever sending: every connection must be dropped by the client and retried.
    REQUIRE(wait_until(
        [&] {
            Socket s = listener.accept();
            if (s.valid()) {
                accepted.push_back(std::move(s));
            }
            return accepted.size() >= 2;
        },
        5000));
    CHECK(rx.stats().disconnects >= 1);
    CHECK(timed_stop(rx) < 100);
}

TEST_CASE("udp: a port already in use fails in start() with a message") {
    Socket taken;
    REQUIRE(taken.open(Socket::Type::Udp));
    REQUIRE(taken.bind(Endpoint{0x7f000001, 0}));
    ReceiverConfig rc;
    rc.transport = Transport::Udp;
    rc.host = "127.0.0.1";
    rc.port = taken.local_endpoint().port;
    Receiver rx;
    std::string error;
    CHECK_FALSE(rx.start(rc, &error));
    CHECK(error.find("bind") != std::string::npos);
    CHECK_FALSE(rx.running());
}

TEST_CASE("receiver: destruction while connecting, connected, or idle never hangs") {
    SimServer server;
    REQUIRE(server.start(server_config(0)));
    for (int i = 0; i < 5; ++i) {
        auto t0 = std::chrono::steady_clock::now();
        {
            Receiver rx;
            ReceiverConfig rc;
            rc.port = i % 2 ? server.tcp_port() : free_port();
            REQUIRE(rx.start(rc));
            std::this_thread::sleep_for(std::chrono::milliseconds(i * 7));
        }
        CHECK(elapsed_ms(t0) < 100 + i * 7);
    }
    { Receiver never_started; }
}
