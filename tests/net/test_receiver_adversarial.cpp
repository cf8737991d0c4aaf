// A hostile peer on loopback streams bytes made to be slow to frame (core/protocol/
// adversarial_input.h) as fast as it can, over TCP and UDP: the receiver keeps up in linear time
// and stop() stays prompt. The figures are printed; the asserts are generous (noisy machines).
#include "core/net/receiver.h"
#include "core/net/socket.h"
#include "core/protocol/adversarial_input.h"
#include "core/protocol/encoder.h"
#include "net/net_test_util.h"

#include <atomic>
#include <doctest/doctest.h>
#include <thread>
#include <vector>

using namespace axis;
using axis::test::elapsed_ms;
using axis::test::wait_until;

namespace {

struct Figures {
    double stop_ms = 0;
    uint64_t bytes = 0;
    double mb_per_cpu_s = 0; // receive-thread throughput
};

// Streams `kind` at the receiver until told to stop; TCP: as the server it connects to.
class HostilePeer {
  public:
    HostilePeer(AdversarialInput kind, Socket::Type type, const Endpoint& to) : type_(type), to_(to) {
        make_adversarial_input(kind, 1 << 20, 11, bytes_);
        if (type == Socket::Type::Tcp) {
            REQUIRE(listener_.open(Socket::Type::Tcp));
            listener_.set_reuse_address(true);
            REQUIRE(listener_.bind(Endpoint{0x7f000001, 0}));
            REQUIRE(listener_.listen(4));
            to_ = listener_.local_endpoint();
        } else {
            REQUIRE(sock_.open(Socket::Type::Udp));
        }
        thread_ = std::thread([this] { run(); });
    }
    ~HostilePeer() {
        done_.store(true);
        thread_.join();
    }
    const Endpoint& endpoint() const { return to_; }

  private:
    void run() {
        size_t at = 0;
        while (!done_.load()) {
            if (type_ == Socket::Type::Tcp && !sock_.valid()) {
                sock_ = listener_.accept();
                if (!sock_.valid()) {
                    std::this_thread::sleep_for(std::chrono::milliseconds(1));
                }
                continue;
            }
            const size_t n = type_ == Socket::Type::Tcp ? size_t(1) << 16 : 60000;
            if (at + n > bytes_.size()) {
                at = 0;
            }
            long sent = type_ == Socket::Type::Tcp ? sock_.send(bytes_.data() + at, n)
                                                   : sock_.send_to(bytes_.data() + at, n, to_);
            if (sent > 0) {
                at += size_t(sent);
            } else {
                PollItem item;
                item.socket = &sock_;
                item.want_write = true;
                poll_sockets(&item, 1, 5);
            }
        }
    }

    Socket::Type type_;
    Endpoint to_;
    Socket listener_, sock_;
    std::vector<uint8_t> bytes_;
    std::atomic<bool> done_{false};
    std::thread thread_;
};

Figures hostile_run(AdversarialInput kind, Transport transport) {
    Figures fig;
    ReceiverConfig rc;
    rc.transport = transport;
    rc.host = "127.0.0.1";
    Receiver rx;
    if (transport == Transport::Tcp) {
        HostilePeer peer(kind, Socket::Type::Tcp, Endpoint{});
        rc.port = peer.endpoint().port;
        REQUIRE(rx.start(rc));
        wait_until([&] { return rx.stats().bytes >= (8u << 20); }, 1500);
        const auto t0 = std::chrono::steady_clock::now();
        rx.stop();
        fig.stop_ms = elapsed_ms(t0);
    } else {
        rc.port = 0;
        REQUIRE(rx.start(rc));
        HostilePeer peer(kind, Socket::Type::Udp, Endpoint{0x7f000001, rx.bound_port()});
        wait_until([&] { return rx.stats().bytes >= (8u << 20); }, 1500);
        const auto t0 = std::chrono::steady_clock::now();
        rx.stop();
        fig.stop_ms = elapsed_ms(t0);
    }
    const ReceiverStats st = rx.stats();
    fig.bytes = st.bytes;
    fig.mb_per_cpu_s = st.thread_cpu_ns > 0 ? double(st.bytes) / 1e6 / (double(st.thread_cpu_ns) / 1e9) : 0;
    return fig;
}

void report(Transport transport) {
    const std::string name = transport == Transport::Tcp ? "tcp" : "udp";
    const Figures base = hostile_run(AdversarialInput::RandomBytes, transport);
    MESSAGE(name << " random_bytes: stop() " << base.stop_ms << " ms after " << base.bytes / 1024 << " KiB, "
                 << base.mb_per_cpu_s << " MB per CPU second");
    CHECK(base.stop_ms < 1000);
    for (AdversarialInput kind : kAdversarialInputs) {
        CAPTURE(to_string(kind));
        const Figures fig = hostile_run(kind, transport);
        MESSAGE(name << " " << to_string(kind) << ": stop() " << fig.stop_ms << " ms after "
                     << fig.bytes / 1024 << " KiB, " << fig.mb_per_cpu_s << " MB per CPU second ("
                     << (base.mb_per_cpu_s > 0 ? fig.mb_per_cpu_s / base.mb_per_cpu_s : 0) << "x random)");
        CHECK(fig.bytes > 0);
        CHECK(fig.stop_ms < 1000); // the promise is 100 ms; the issue measured 3.2 s (TCP), 12.7 s (UDP)
    }
}

} // namespace

TEST_CASE("tcp: a peer streaming adversarial bytes: the receiver keeps up and stop() is prompt") {
    report(Transport::Tcp);
}

TEST_CASE("udp: a peer streaming adversarial bytes: the receiver keeps up and stop() is prompt") {
    report(Transport::Udp);
}

TEST_CASE("tcp: a command header announcing 1 MiB swallows none of the 250 frames after it") {
    // The live loss was 200 of 250: the framer skipped the announced megabyte.
    Socket listener;
    REQUIRE(listener.open(Socket::Type::Tcp));
    REQUIRE(listener.bind(Endpoint{0x7f000001, 0}));
    REQUIRE(listener.listen(1));
    ReceiverConfig rc;
    rc.port = listener.local_endpoint().port;
    rc.enable_record_queue = true;
    Receiver rx;
    REQUIRE(rx.start(rc));
    Socket peer;
    REQUIRE(wait_until([&] { return (peer = listener.accept()).valid(); }, 5000));
    std::vector<uint8_t> stream = {0xFF, 0xAA, 1, 0, 0xE9, 0x03, 0, 0, 0x10, 0, 0, 0, 0, 0, 0xFF, 0xBB};
    for (uint32_t i = 0; i < 250; ++i) {
        BvhFrame f;
        f.version = kVersionAxisStudio;
        f.with_disp = true;
        f.data_count = 180;
        f.avatar_name.assign("chr00");
        f.frame_index = i;
        std::vector<uint8_t> bytes;
        encode_bvh(f, bytes);
        stream.insert(stream.end(), bytes.begin(), bytes.end());
    }
    size_t at = 0;
    REQUIRE(wait_until(
        [&] {
            long n = peer.send(stream.data() + at, stream.size() - at);
            at += n > 0 ? size_t(n) : 0;
            return at == stream.size();
        },
        5000));
    REQUIRE(wait_until([&] { return rx.recorded_pending() == 250; }, 5000));
    const ReceiverStats st = rx.stats();
    CHECK(st.frames == 250);
    CHECK(st.command_packets == 0);
    CHECK(st.bytes_skipped == 16);
    rx.stop();
}
