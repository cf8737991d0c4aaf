// Network benchmarks (group "net"), all on 127.0.0.1 in this process:
//   net_latency_tcp      send of one 1480-byte frame -> frame readable in the mailbox (p50, p99),
//                        against a plain socket thread that recv()s the same bytes and flags them
//   net_throughput_tcp   frames through the receive thread as fast as a sender can push them
//                        (wall ns per frame; frames/s), against plain recv() of the same bytes
//   net_receive_cpu      CPU time of the receive thread per frame, against the plain recv() thread
#include "bench.h"

#include "core/net/receiver.h"
#include "core/net/socket.h"
#include "core/protocol/bone_table.h"
#include "core/protocol/encoder.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <thread>
#include <vector>

namespace axis::cli {

namespace {

using clock = std::chrono::steady_clock;

int64_t now_ns() {
    return monotonic_ns();
}

int64_t thread_cpu_now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

std::vector<uint8_t> frame_bytes(uint32_t frame_index) {
    BvhFrame f;
    f.version = kVersionAxisStudio;
    f.with_disp = true;
    f.avatar_name.assign("chr00");
    f.data_count = uint16_t(bvh_value_count(kBoneCount, true, false));
    f.frame_index = frame_index;
    for (int i = 0; i < f.data_count; ++i) {
        f.values[size_t(i)] = float(i % 90) - 45.0f;
    }
    std::vector<uint8_t> out;
    encode_bvh(f, out);
    return out;
}

void set_frame_index(std::vector<uint8_t>& frame, uint32_t index) {
    for (int i = 0; i < 4; ++i) {
        frame[size_t(46 + i)] = uint8_t(index >> (8 * i));
    }
}

bool send_all(Socket& s, const uint8_t* data, size_t size) {
    while (size > 0) {
        long n = s.send(data, size);
        if (n > 0) {
            data += n;
            size -= size_t(n);
        } else if (n == kIoWouldBlock) {
            PollItem item;
            item.socket = &s;
            item.want_write = true;
            poll_sockets(&item, 1, 100);
        } else {
            return false;
        }
    }
    return true;
}

// A connected loopback pair: `client` from connect, `server` from accept.
bool socket_pair(Socket& listener, Socket& client, Socket& server) {
    if (!listener.open(Socket::Type::Tcp) || !listener.bind(Endpoint{0x7f000001, 0}) || !listener.listen(4)) {
        return false;
    }
    if (!client.open(Socket::Type::Tcp)) {
        return false;
    }
    client.connect(Endpoint{0x7f000001, listener.local_endpoint().port});
    for (int i = 0; i < 1000 && !server.valid(); ++i) {
        server = listener.accept();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    client.set_no_delay(true);
    server.set_no_delay(true);
    return server.valid();
}

// Receiver connected to a listener of ours; returns the accepted server-side socket.
bool connect_receiver(Receiver& rx, Socket& listener, Socket& server) {
    if (!listener.open(Socket::Type::Tcp) || !listener.bind(Endpoint{0x7f000001, 0}) || !listener.listen(4)) {
        return false;
    }
    ReceiverConfig cfg;
    cfg.port = listener.local_endpoint().port;
    cfg.inactivity_timeout_ms = 0;
    if (!rx.start(cfg)) {
        return false;
    }
    for (int i = 0; i < 2000 && !server.valid(); ++i) {
        server = listener.accept();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    server.set_no_delay(true);
    server.set_send_buffer(1 << 20);
    for (int i = 0; i < 2000 && !rx.connected(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return server.valid() && rx.connected();
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) {
        return 0;
    }
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5))];
}

// Plain baseline: a thread waits in poll(), recv()s whole frames and publishes their count.
struct PlainReceiver {
    Socket socket;
    std::atomic<bool> stop{false};
    std::atomic<uint64_t> frames{0};
    std::atomic<int64_t> cpu_ns{0};
    std::thread thread;
    size_t frame_size = 0;

    void start() {
        thread = std::thread([this] {
            std::vector<uint8_t> buf(1 << 16);
            size_t have = 0;
            while (!stop.load(std::memory_order_relaxed)) {
                PollItem item;
                item.socket = &socket;
                item.want_read = true;
                poll_sockets(&item, 1, 20);
                for (;;) {
                    long n = socket.recv(buf.data(), buf.size());
                    if (n <= 0) {
                        break;
                    }
                    have += size_t(n);
                    frames.store(frames.load(std::memory_order_relaxed) + have / frame_size,
                                 std::memory_order_release);
                    have %= frame_size;
                }
            }
            cpu_ns.store(thread_cpu_now());
        });
    }
    void finish() {
        stop.store(true);
        thread.join();
    }
};

void latency(std::vector<BenchResult>& out, bool quick) {
    const int samples = quick ? 300 : 3000;
    std::vector<uint8_t> frame = frame_bytes(0);
    std::vector<double> ours, plain;
    {
        Receiver rx;
        Socket listener, server;
        if (!connect_receiver(rx, listener, server)) {
            std::fprintf(stderr, "bench net: cannot connect on loopback\n");
            return;
        }
        auto latest = std::make_unique<BvhFrame>();
        for (uint32_t i = 1; i <= uint32_t(samples); ++i) {
            set_frame_index(frame, i);
            const int64_t t0 = now_ns();
            send_all(server, frame.data(), frame.size());
            const int64_t give_up = t0 + 1000000000;
            while (!(rx.latest_bvh(0, *latest) && latest->frame_index == i) && now_ns() < give_up) {
            }
            ours.push_back(double(now_ns() - t0));
            // Roughly a 1 kHz stream, so the receive thread really goes back to sleep in poll().
            std::this_thread::sleep_for(std::chrono::microseconds(500));
        }
    }
    {
        Socket listener, client, server;
        if (!socket_pair(listener, client, server)) {
            return;
        }
        PlainReceiver pr;
        pr.socket = std::move(client);
        pr.frame_size = frame.size();
        pr.start();
        for (int i = 1; i <= samples; ++i) {
            const int64_t t0 = now_ns();
            send_all(server, frame.data(), frame.size());
            const int64_t give_up = t0 + 1000000000;
            while (pr.frames.load(std::memory_order_acquire) < uint64_t(i) && now_ns() < give_up) {
            }
            plain.push_back(double(now_ns() - t0));
            std::this_thread::sleep_for(std::chrono::microseconds(500));
        }
        pr.finish();
    }
    BenchResult r;
    r.name = "net_latency_tcp_p50";
    r.ns_per_op = percentile(ours, 0.5);
    r.baseline = "plain_recv_thread_p50";
    r.baseline_ns_per_op = percentile(plain, 0.5);
    char extra[160];
    std::snprintf(
        extra, sizeof extra, "\"p50_us\":%.1f,\"p99_us\":%.1f,\"baseline_p99_us\":%.1f,\"samples\":%d",
        percentile(ours, 0.5) / 1e3, percentile(ours, 0.99) / 1e3, percentile(plain, 0.99) / 1e3, samples);
    r.extra_json = extra;
    out.push_back(r);
    BenchResult p99 = r;
    p99.name = "net_latency_tcp_p99";
    p99.ns_per_op = percentile(ours, 0.99);
    p99.baseline = "plain_recv_thread_p99";
    p99.baseline_ns_per_op = percentile(plain, 0.99);
    p99.extra_json = "\"target_p99_us\":1000";
    out.push_back(p99);
}

void throughput(std::vector<BenchResult>& out, bool quick) {
    const uint32_t frames = quick ? 20000 : 200000;
    // 64 frames per send, indices counting up so no gap is ever reported.
    std::vector<uint8_t> block;
    const size_t frame_size = frame_bytes(0).size();
    double ours_ns = 0, ours_cpu = 0, plain_ns = 0, plain_cpu = 0;
    {
        Receiver rx;
        Socket listener, server;
        if (!connect_receiver(rx, listener, server)) {
            return;
        }
        const uint64_t before = rx.stats().frames;
        const int64_t cpu_before = rx.stats().thread_cpu_ns;
        const int64_t t0 = now_ns();
        std::vector<uint8_t> f = frame_bytes(0);
        for (uint32_t i = 0; i < frames; i += 64) {
            block.clear();
            for (uint32_t k = 0; k < 64; ++k) {
                set_frame_index(f, i + k + 1);
                block.insert(block.end(), f.begin(), f.end());
            }
            send_all(server, block.data(), block.size());
        }
        const uint64_t want = before + (frames + 63) / 64 * 64;
        const int64_t give_up = now_ns() + 20000000000LL;
        while (rx.stats().frames < want && now_ns() < give_up) {
            std::this_thread::sleep_for(std::chrono::microseconds(100));
        }
        const int64_t t1 = now_ns();
        const ReceiverStats s = rx.stats();
        rx.stop(); // publishes the final thread CPU time
        const double n = double(s.frames - before);
        ours_ns = double(t1 - t0) / n;
        ours_cpu = double(rx.stats().thread_cpu_ns - cpu_before) / n;
    }
    {
        Socket listener, client, server;
        if (!socket_pair(listener, client, server)) {
            return;
        }
        server.set_send_buffer(1 << 20);
        PlainReceiver pr;
        pr.socket = std::move(client);
        pr.frame_size = frame_size;
        const int64_t cpu0 = 0;
        pr.start();
        const int64_t t0 = now_ns();
        for (uint32_t i = 0; i < frames; i += 64) {
            send_all(server, block.data(), block.size());
        }
        const uint64_t want = (frames + 63) / 64 * 64;
        const int64_t give_up = now_ns() + 20000000000LL;
        while (pr.frames.load() < want && now_ns() < give_up) {
            std::this_thread::sleep_for(std::chrono::microseconds(100));
        }
        const int64_t t1 = now_ns();
        pr.finish();
        plain_ns = double(t1 - t0) / double(want);
        plain_cpu = double(pr.cpu_ns.load() - cpu0) / double(want);
    }
    BenchResult r;
    r.name = "net_throughput_tcp";
    r.ns_per_op = ours_ns;
    r.baseline = "plain_recv_same_bytes";
    r.baseline_ns_per_op = plain_ns;
    char extra[96];
    std::snprintf(extra, sizeof extra, "\"frames_per_s\":%.0f,\"baseline_frames_per_s\":%.0f", 1e9 / ours_ns,
                  1e9 / plain_ns);
    r.extra_json = extra;
    out.push_back(r);
    BenchResult c;
    c.name = "net_receive_cpu_per_frame";
    c.ns_per_op = ours_cpu;
    c.baseline = "plain_recv_thread_cpu_per_frame";
    c.baseline_ns_per_op = plain_cpu;
    out.push_back(c);
}

void run(std::vector<BenchResult>& out, bool quick) {
    latency(out, quick);
    throughput(out, quick);
}

} // namespace

AXIS_BENCH(net, "net", run);

} // namespace axis::cli
