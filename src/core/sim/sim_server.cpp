#include "sim_server.h"

#include "core/base/clock.h"
#include "core/net/socket.h"
#include "core/remote/remote_message.h"
#include "core/sim/sim_commands.h"
#include "core/sim/simulator.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace axis {

namespace {
constexpr int kMaxPollMs = 50;
constexpr int64_t kMaxPollGapNs = 10'000'000;
constexpr int64_t kMs = 1000000;

struct Client {
    Socket socket;
    std::vector<uint8_t> pending;
    size_t sent = 0; // of pending
    RemoteMessageReader commands;
};
} // namespace

struct SimServer::Impl {
    SimServerConfig cfg;
    Simulator sim;
    SimBatch batch;
    Socket listener, udp;
    Endpoint udp_to;
    Wakeup wake;
    std::vector<Client> clients;
    SimCommands commands;
    std::vector<uint8_t> replies;
    std::thread thread;
    std::atomic<bool> stop_requested{false}, running{false};
    std::atomic<uint16_t> port{0}, udp_local_port{0};
    RemoteMessageReader udp_commands;
    std::atomic<int> client_count{0};
    std::atomic<uint64_t> batches{0}, bytes{0}, refused{0};
    std::atomic<int64_t> last_due{0};
    std::mutex done_mutex;
    std::condition_variable done_cv;
    bool done = false;
    std::mutex log_mutex; // guards log, log_dropped
    std::deque<std::string> log;
    uint64_t log_dropped = 0;

    // Thread note: the streaming thread (SimCommands' log).
    void add_log(const std::string& line) {
        std::lock_guard<std::mutex> lock(log_mutex);
        if (log.size() >= kMaxLogLines) {
            log.pop_front();
            ++log_dropped;
        }
        log.push_back(line);
    }

    // False when the client has to go (error, or too far behind).
    bool flush(Client& c) {
        while (c.sent < c.pending.size()) {
            long n = c.socket.send(c.pending.data() + c.sent, c.pending.size() - c.sent);
            if (n > 0) {
                c.sent += size_t(n);
            } else if (n == kIoWouldBlock) {
                break;
            } else {
                return false;
            }
        }
        if (c.sent == c.pending.size()) {
            c.pending.clear();
            c.sent = 0;
        }
        return true;
    }

    bool send_to_client(Client& c, const uint8_t* data, size_t size) {
        if (c.pending.size() - c.sent + size > cfg.client_buffer) {
            return false;
        }
        if (c.sent > 0 && c.sent * 2 > c.pending.size()) {
            c.pending.erase(c.pending.begin(), c.pending.begin() + long(c.sent));
            c.sent = 0;
        }
        c.pending.insert(c.pending.end(), data, data + size);
        return flush(c);
    }

    // Each datagram is one command message (protocol.md §14); replies go to the stream's destination.
    void read_udp_commands() {
        uint8_t in[2048];
        for (int i = 0; i < 64; ++i) {
            Endpoint from;
            long r = udp.recv_from(in, sizeof in, &from);
            if (r <= 0) {
                return;
            }
            udp_commands.reset();
            udp_commands.feed(in, size_t(r));
            std::string_view json;
            while (udp_commands.next(json)) {
                commands.handle(json, monotonic_ns());
            }
        }
    }

    // Tells a client over the limit why it is closed at once (a Notify message it can print),
    // instead of a silent close that reads as "no frames yet".
    void refuse(Socket& s) {
        const std::string json =
            "{\"Type\":\"Notify\",\"ServerFull\":{\"MaxClients\":" + std::to_string(cfg.max_clients) +
            "},\"Message\":\"the server takes at most " + std::to_string(cfg.max_clients) + " clients\"}";
        std::vector<uint8_t> message;
        if (encode_remote_message(json, message)) {
            s.send(message.data(), message.size()); // a fresh socket's buffer holds it; best effort
        }
        refused.fetch_add(1);
    }

    void accept_clients() {
        for (;;) {
            Socket s = listener.accept();
            if (!s.valid()) {
                return;
            }
            if (int(clients.size()) >= cfg.max_clients) {
                refuse(s);
                continue; // closes it
            }
            s.set_no_delay(true);
            s.set_send_buffer(1 << 20);
            Client c;
            c.socket = std::move(s);
            c.pending.reserve(1 << 16);
            clients.push_back(std::move(c));
            client_count.store(int(clients.size()));
        }
    }

    // hold_slow_clients: false while a client could not queue the batch without being dropped.
    bool clients_have_room() const {
        if (!cfg.hold_slow_clients) {
            return true;
        }
        for (const Client& c : clients) {
            if (c.pending.size() - c.sent + batch.bytes.size() > cfg.client_buffer && !c.pending.empty()) {
                return false;
            }
        }
        return true;
    }

    void send_batch() {
        for (size_t i = 0; i < clients.size();) {
            if (!send_to_client(clients[i], batch.bytes.data(), batch.bytes.size())) {
                clients.erase(clients.begin() + long(i));
                client_count.store(int(clients.size()));
            } else {
                ++i;
            }
        }
        if (udp.valid()) {
            for (const SimPacket& p : batch.packets) {
                size_t split = cfg.udp_split ? cfg.udp_split : p.size;
                for (size_t off = 0; off < p.size; off += split) {
                    udp.send_to(batch.bytes.data() + p.offset + off, std::min(split, size_t(p.size) - off),
                                udp_to);
                }
            }
        }
        batches.fetch_add(1);
        bytes.fetch_add(batch.bytes.size());
        last_due.store(batch.due_ns);
        commands.on_stream(batch.bytes.data(), batch.bytes.size(), monotonic_ns());
    }

    // Replies to remote-control commands that are due go to every TCP client (UDP: to the
    // stream's destination).
    void send_replies(int64_t now) {
        if (!commands.take(now, replies)) {
            return;
        }
        for (size_t i = 0; i < clients.size();) {
            if (!send_to_client(clients[i], replies.data(), replies.size())) {
                clients.erase(clients.begin() + long(i));
                client_count.store(int(clients.size()));
            } else {
                ++i;
            }
        }
        if (udp.valid()) {
            udp.send_to(replies.data(), replies.size(), udp_to);
        }
        commands.on_stream(replies.data(), replies.size(), now);
    }

    void run() {
        bool have = sim.next(batch);
        bool started = !(cfg.tcp && cfg.wait_for_clients > 0);
        int64_t start = monotonic_ns();
        int64_t last_poll = start;
        while (!stop_requested.load(std::memory_order_acquire)) {
            if (!have || (cfg.max_batches && batches.load() >= cfg.max_batches)) {
                break;
            }
            int64_t now = monotonic_ns();
            send_replies(now);
            const bool held = !clients_have_room();
            if (started && now >= start + batch.due_ns && !held) {
                send_batch();
                have = sim.next(batch);
                // Behind schedule (an overloaded machine) the sockets are still looked at every
                // kMaxPollGapNs, so clients are accepted and commands read.
                if (!have || now - last_poll < kMaxPollGapNs) {
                    continue;
                }
            }
            PollItem items[kMaxPollItems];
            size_t n = 0;
            items[n].socket = &wake.socket();
            items[n++].want_read = true;
            if (listener.valid()) {
                items[n].socket = &listener;
                items[n++].want_read = true;
            }
            const size_t udp_item = n;
            if (udp.valid()) {
                items[n].socket = &udp;
                items[n++].want_read = true;
            }
            size_t first_client = n;
            for (Client& c : clients) {
                if (n >= kMaxPollItems) {
                    break;
                }
                items[n].socket = &c.socket;
                items[n].want_read = true; // notices closed clients
                items[n++].want_write = !c.pending.empty();
            }
            int timeout = kMaxPollMs;
            const int64_t reply_due = commands.next_due_ns();
            if (reply_due != INT64_MAX) {
                timeout =
                    int(std::min<int64_t>(timeout, reply_due <= now ? 0 : (reply_due - now + kMs - 1) / kMs));
            }
            if (started && !held) {
                int64_t left = start + batch.due_ns - now;
                timeout = int(std::min<int64_t>(timeout, left <= 0 ? 0 : (left + kMs - 1) / kMs));
                // Sub-millisecond waits: spin-free short sleep keeps 240 Hz on time.
                if (left > 0 && left < kMs) {
                    std::this_thread::sleep_for(std::chrono::nanoseconds(left));
                    continue;
                }
            }
            poll_sockets(items, n, timeout);
            last_poll = monotonic_ns();
            if (items[0].readable) {
                wake.drain();
            }
            if (udp.valid() && items[udp_item].readable) {
                read_udp_commands();
            }
            if (listener.valid() && items[1].readable) {
                accept_clients();
                if (!started && int(clients.size()) >= cfg.wait_for_clients) {
                    started = true;
                    start = monotonic_ns() - batch.due_ns;
                }
            }
            for (size_t i = first_client, k = 0; i < n && k < clients.size(); ++i) {
                Client& c = clients[k];
                bool drop = false;
                if (items[i].readable || items[i].failed) {
                    uint8_t in[2048];
                    long r = c.socket.recv(in, sizeof in);
                    drop = r == 0 || r == kIoError;
                    if (r > 0) {
                        // What a client sends is remote-control commands (anything else is skipped).
                        c.commands.feed(in, size_t(r));
                        std::string_view json;
                        while (c.commands.next(json)) {
                            commands.handle(json, monotonic_ns());
                        }
                    }
                }
                if (!drop && items[i].writable) {
                    drop = !flush(c);
                }
                if (drop) {
                    clients.erase(clients.begin() + long(k));
                    client_count.store(int(clients.size()));
                } else {
                    ++k;
                }
            }
        }
        // Let queued bytes reach the clients before closing (bounded; longer for a replay, whose
        // clients were waited for all along).
        int64_t until = monotonic_ns() + (cfg.hold_slow_clients ? 10'000 : 200) * kMs;
        while (!stop_requested.load() && monotonic_ns() < until) {
            bool pending = false;
            for (Client& c : clients) {
                if (!c.pending.empty() && flush(c) && !c.pending.empty()) {
                    pending = true;
                }
            }
            if (!pending) {
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        commands.close();
        {
            std::lock_guard<std::mutex> lock(done_mutex);
            done = true;
        }
        done_cv.notify_all();
    }
};

SimServer::SimServer() : impl_(new Impl) {}
SimServer::~SimServer() {
    stop();
}

bool SimServer::start(const SimServerConfig& config, std::string* error) {
    stop();
    Impl& d = *impl_;
    d.cfg = config;
    d.stop_requested.store(false);
    d.batches.store(0);
    d.bytes.store(0);
    d.last_due.store(0);
    d.clients.clear();
    d.client_count.store(0);
    d.done = false;
    if (!d.sim.open(config.sim, error)) {
        return false;
    }
    d.commands.configure(config.sim.commands, &d.sim,
                         config.tcp ? CaptureTransport::Tcp : CaptureTransport::Udp);
    d.commands.set_log([&d](const std::string& line) { d.add_log(line); });
    if (!d.wake.socket().valid() && !d.wake.open(error)) {
        return false;
    }
    if (!config.tcp && !config.udp) {
        if (error) {
            *error = "the simulator server needs TCP or UDP";
        }
        return false;
    }
    d.listener.close();
    d.udp.close();
    if (config.tcp) {
        Endpoint local;
        if (!resolve_host(config.tcp_host, config.tcp_port, local, error) ||
            !d.listener.open(Socket::Type::Tcp, error, local.is_v6)) {
            return false;
        }
        d.listener.set_reuse_address(true);
        if (!d.listener.bind(local, error) || !d.listener.listen(16, error)) {
            d.listener.close();
            return false;
        }
        d.port.store(d.listener.local_endpoint().port);
    }
    if (config.udp) {
        if (!resolve_host(config.udp_host, config.udp_port, d.udp_to, error) ||
            !d.udp.open(Socket::Type::Udp, error, d.udp_to.is_v6)) {
            d.listener.close();
            return false;
        }
        d.udp.set_send_buffer(4 << 20);
        Endpoint local;
        // The command port listens on tcp_host, in the destination's family (its loopback when
        // tcp_host is the other family's, e.g. the default 127.0.0.1 with a [::1] destination).
        const bool ok = resolve_host(config.tcp_host, 0, local, error);
        if (ok && local.is_v6 != d.udp_to.is_v6) {
            resolve_host(d.udp_to.is_v6 ? "::1" : "127.0.0.1", 0, local, error);
        }
        if (!ok || !d.udp.bind(local, error)) {
            d.udp.close();
            d.listener.close();
            return false;
        }
        d.udp_local_port.store(d.udp.local_endpoint().port);
    }
    d.running.store(true);
    d.thread = std::thread([&d] {
        d.run();
        d.running.store(false);
    });
    return true;
}

void SimServer::stop() {
    Impl& d = *impl_;
    if (d.thread.joinable()) {
        d.stop_requested.store(true);
        d.wake.signal();
        d.thread.join();
    }
    d.clients.clear();
    d.client_count.store(0);
    d.listener.close();
    d.udp.close();
    d.running.store(false);
}

bool SimServer::running() const {
    return impl_->running.load();
}

bool SimServer::wait_finished(int timeout_ms) {
    std::unique_lock<std::mutex> lock(impl_->done_mutex);
    return impl_->done_cv.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return impl_->done; });
}

uint16_t SimServer::tcp_port() const {
    return impl_->port.load();
}
uint16_t SimServer::udp_port() const {
    return impl_->udp_local_port.load();
}
uint64_t SimServer::clients_refused() const {
    return impl_->refused.load();
}

int SimServer::clients() const {
    return impl_->client_count.load();
}
uint64_t SimServer::batches_sent() const {
    return impl_->batches.load();
}
uint64_t SimServer::bytes_sent() const {
    return impl_->bytes.load();
}
int64_t SimServer::last_due_ns() const {
    return impl_->last_due.load();
}
CaptureSourceStats SimServer::capture_stats() const {
    return impl_->sim.capture_stats();
}

uint64_t SimServer::incomplete_takes() const {
    return impl_->commands.incomplete_takes();
}

bool SimServer::next_log(std::string& line) {
    Impl& d = *impl_;
    std::lock_guard<std::mutex> lock(d.log_mutex);
    if (d.log_dropped) {
        line = std::to_string(d.log_dropped) + " earlier log lines dropped";
        d.log_dropped = 0;
        return true;
    }
    if (d.log.empty()) {
        return false;
    }
    line = std::move(d.log.front());
    d.log.pop_front();
    return true;
}

} // namespace axis
