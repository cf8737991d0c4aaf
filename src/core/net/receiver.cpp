#include "receiver.h"

#include "core/io/capture_file.h"
#include "core/net/frame_pipeline.h"
#include "core/net/sender_table.h"
#include "core/net/socket.h"
#include "core/protocol/encoder.h"
#include "core/relay/relay_outbox.h"
#include "core/remote/remote_channel.h"

#include <algorithm>
#include <atomic>
#include <ctime>
#include <thread>

namespace axis {

namespace {

constexpr size_t kReadBuffer = 1 << 16;
// The longest the thread sleeps without looking at the clock: bounds stale detection delay.
constexpr int kMaxPollMs = 50;
constexpr int64_t kMs = 1000000;

int64_t thread_cpu_ns() {
    timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) {
        return 0;
    }
    return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

int poll_timeout(int64_t now, int64_t deadline) {
    if (deadline <= now) {
        return 0;
    }
    int64_t ms = (deadline - now + kMs - 1) / kMs;
    return int(std::min<int64_t>(ms, kMaxPollMs));
}

CaptureTransport capture_transport(Transport t) {
    switch (t) {
    case Transport::Tcp:
        return CaptureTransport::Tcp;
    case Transport::Udp:
        return CaptureTransport::Udp;
    case Transport::Simulated:
    case Transport::Relay: // rebuilt frames, like a simulator's
        return CaptureTransport::Simulated;
    }
    return CaptureTransport::Unknown;
}

} // namespace

struct Receiver::Impl {
    ReceiverConfig cfg;
    FramePipeline pipeline;
    Wakeup wake;
    std::thread thread;
    std::atomic<bool> stop_requested{false};
    std::atomic<bool> running{false};
    std::atomic<bool> connected{false};
    std::atomic<uint16_t> bound_port{0};
    std::atomic<bool> capture_failed{false};
    // Frames whose bytes are all in the capture: counted as they are written, so the owner never
    // has to read the file back to know what it holds.
    std::atomic<uint64_t> capture_frames{0};
    uint64_t capture_marked = 0; // thread only: frames complete in what was handed to the capture

    Socket udp;                          // bound in start(), used by the thread
    std::unique_ptr<FrameSource> source; // Simulated: opened by start() from cfg.source
    std::unique_ptr<uint8_t[]> buffer;
    Framer stream_framer; // TCP connection / source
    SenderTable senders;  // UDP: one framer per sender, bounded
    CaptureWriter capture;
    int64_t last_tick_ns = 0;
    std::string last_error; // thread only: suppresses repeats of the same connect error

    // Remote control: requests from any thread, sent and answered on the network thread.
    RemoteChannel remote;
    std::vector<uint8_t> command_out; // TCP: bytes of commands not yet accepted by the socket
    size_t command_out_sent = 0;
    Endpoint command_to;                 // UDP: Axis Studio's address (port 0: none configured)
    std::vector<uint8_t> source_replies; // Simulated: the source's replies, as stream bytes

    relay::RelayInbox relay_in;            // Relay: packets from the main thread
    std::unique_ptr<BvhFrame> relay_frame; // Relay: the frame rebuilt from a pose packet
    std::vector<uint8_t> relay_bytes;      // ...and its wire bytes, which take the socket path's route

    // TCP: queue what the main thread asked for and push it into the socket. Without a
    // connection the requests fail at once (while connecting they wait).
    void send_commands_tcp(Socket& sock, bool connected, bool connecting, int64_t now) {
        RemoteChannel::Outgoing out;
        if (!connected) {
            if (!connecting) {
                while (remote.take_outgoing(out)) {
                    remote.fail(out.index, "not connected to Axis Studio", now);
                }
            }
            return;
        }
        while (command_out.size() < (1 << 16) && remote.take_outgoing(out)) {
            command_out.insert(command_out.end(), out.bytes.begin(), out.bytes.end());
        }
        while (command_out_sent < command_out.size()) {
            long n = sock.send(command_out.data() + command_out_sent, command_out.size() - command_out_sent);
            if (n <= 0) {
                break; // would block (poll for writable) or an error the read side reports
            }
            command_out_sent += size_t(n);
        }
        if (command_out_sent == command_out.size()) {
            command_out.clear();
            command_out_sent = 0;
        }
    }

    void send_commands_udp(int64_t now) {
        RemoteChannel::Outgoing out;
        while (remote.take_outgoing(out)) {
            if (command_to.port == 0) {
                remote.fail(out.index, "no Axis Studio address for UDP commands (command_host)", now);
            } else if (udp.send_to(out.bytes.data(), out.bytes.size(), command_to) !=
                       long(out.bytes.size())) {
                remote.fail(out.index,
                            "UDP send to " + command_to.to_string() + " failed: " + last_socket_error(), now);
            }
        }
    }

    // Simulated: the request bytes go to the source, and its replies into the same framer as
    // the frames, as if they had come down a connection.
    void run_source_commands(int64_t now) {
        RemoteChannel::Outgoing out;
        while (remote.take_outgoing(out)) {
            source->request(out.bytes.data(), out.bytes.size(), now);
        }
        if (source->replies(now, source_replies)) {
            on_bytes(stream_framer, source_replies.data(), source_replies.size(), now, 0, 0);
        }
    }

    void tick(int64_t now) {
        if (now - last_tick_ns >= 20 * kMs) {
            last_tick_ns = now;
            pipeline.set_thread_cpu_ns(thread_cpu_ns());
            pipeline.tick(now);
            capture_checked(capture.flush_if_due(now), now);
            capture_frames.store(capture.durable_mark(), std::memory_order_relaxed);
            remote.tick(now);
        }
    }

    // A capture that cannot be written is reported once; the owner decides whether to stop.
    void capture_checked(bool ok, int64_t now) {
        if (!ok && capture.failed() && !capture_failed.exchange(true)) {
            pipeline.post_event(ReceiverEventType::Error, "capture: " + capture.error(), now);
        }
    }

    void on_bytes(Framer& framer, const uint8_t* data, size_t size, int64_t now, uint32_t ip, uint16_t port) {
        bool written = false;
        if (capture.is_open()) {
            written = capture.write(now, ip, port, data, size);
            capture_checked(written, now);
        }
        const uint64_t before = framer.stats().frames;
        pipeline.feed(framer, data, size, now);
        if (written) {
            // A frame completed by these bytes is in the file once these bytes reach the OS (earlier
            // chunks of it were written too, or the capture would have failed before).
            capture_marked += framer.stats().frames - before;
            capture.mark(capture_marked);
            capture_frames.store(capture.durable_mark(), std::memory_order_relaxed);
        }
    }

    void report_error(const std::string& text, int64_t now) {
        if (text != last_error) {
            last_error = text;
            pipeline.post_event(ReceiverEventType::Error, text, now);
        }
    }

    void run_tcp();
    void run_udp();
    void run_sim();
    void run_relay();
    void run() {
        switch (cfg.transport) {
        case Transport::Tcp:
            run_tcp();
            break;
        case Transport::Udp:
            run_udp();
            break;
        case Transport::Simulated:
            run_sim();
            break;
        case Transport::Relay:
            run_relay();
            break;
        }
        connected.store(false);
        pipeline.set_thread_cpu_ns(thread_cpu_ns());
        pipeline.publish_totals();
        if (capture.is_open()) {
            capture_checked(capture.close(), monotonic_ns());
            capture_frames.store(capture.durable_mark(), std::memory_order_relaxed);
        }
    }
};

void Receiver::Impl::run_tcp() {
    enum class State { Idle, Connecting, Connected } state = State::Idle;
    Socket sock;
    int64_t retry_at = 0, deadline = 0, last_rx = 0;
    int backoff = cfg.reconnect_min_ms; // clamp_to_limits: 1..reconnect_max_ms
    const std::string target = (cfg.host.find(':') != std::string::npos ? "[" + cfg.host + "]" : cfg.host) +
                               ":" + std::to_string(cfg.port);

    auto fail = [&](const std::string& why, int64_t now) {
        sock.close();
        command_out.clear(); // its requests report "no reply" when they time out
        command_out_sent = 0;
        if (state == State::Connected) {
            connected.store(false);
            pipeline.count_disconnect();
            pipeline.post_event(ReceiverEventType::Disconnected, why, now);
            last_error.clear();
            backoff = cfg.reconnect_min_ms;
        } else {
            report_error(why, now);
        }
        state = State::Idle;
        retry_at = now + int64_t(backoff) * kMs;
        backoff = std::min(backoff * 2, cfg.reconnect_max_ms);
    };
    auto on_connected = [&](int64_t now) {
        state = State::Connected;
        last_rx = now;
        sock.set_no_delay(true);
        stream_framer.reset();
        if (capture.is_open()) { // readers reset their framers here too
            capture_checked(capture.write_boundary(now), now);
        }
        connected.store(true);
        pipeline.count_connect();
        pipeline.post_event(ReceiverEventType::Connected, target, now);
        last_error.clear();
        backoff = cfg.reconnect_min_ms;
    };

    while (!stop_requested.load(std::memory_order_acquire)) {
        int64_t now = monotonic_ns();
        if (state == State::Idle && now >= retry_at) {
            Endpoint ep;
            std::string error;
            if (!resolve_host(cfg.host, cfg.port, ep, &error) ||
                !sock.open(Socket::Type::Tcp, &error, ep.is_v6)) {
                fail(error, now);
            } else {
                sock.set_receive_buffer(1 << 20);
                switch (sock.connect(ep, &error)) {
                case Socket::ConnectResult::Connected:
                    on_connected(now);
                    break;
                case Socket::ConnectResult::InProgress:
                    state = State::Connecting;
                    deadline = now + int64_t(std::max(1, cfg.connect_timeout_ms)) * kMs;
                    break;
                case Socket::ConnectResult::Failed:
                    fail("connect to " + target + ": " + error, now);
                    break;
                }
            }
        }

        send_commands_tcp(sock, state == State::Connected, state == State::Connecting, now);
        PollItem items[2];
        items[0].socket = &wake.socket();
        items[0].want_read = true;
        size_t count = 1;
        int64_t wake_at = now + kMaxPollMs * kMs;
        if (state == State::Connecting) {
            items[1].socket = &sock;
            items[1].want_write = true;
            count = 2;
            wake_at = std::min(wake_at, deadline);
        } else if (state == State::Connected) {
            items[1].socket = &sock;
            items[1].want_read = true;
            items[1].want_write = !command_out.empty();
            count = 2;
            if (cfg.inactivity_timeout_ms > 0) {
                wake_at = std::min(wake_at, last_rx + int64_t(cfg.inactivity_timeout_ms) * kMs);
            }
        } else {
            wake_at = std::min(wake_at, retry_at);
        }
        poll_sockets(items, count, poll_timeout(now, wake_at));
        if (items[0].readable) {
            wake.drain();
        }
        now = monotonic_ns();

        if (state == State::Connecting) {
            if (items[1].writable || items[1].failed) {
                std::string error;
                if (sock.finish_connect(&error)) {
                    on_connected(now);
                } else {
                    fail("connect to " + target + ": " + error, now);
                }
            } else if (now >= deadline) {
                fail("connect to " + target + ": timed out", now);
            }
        } else if (state == State::Connected) {
            if (items[1].readable || items[1].failed) {
                // Bounded so that a flood cannot starve stop() or the stale checks; each read is
                // at most kReadBuffer bytes of linear-time framing, and stop() is looked at
                // between reads.
                for (int i = 0; i < 64 && !stop_requested.load(std::memory_order_relaxed); ++i) {
                    long n = sock.recv(buffer.get(), kReadBuffer);
                    if (n > 0) {
                        now = monotonic_ns();
                        last_rx = now;
                        on_bytes(stream_framer, buffer.get(), size_t(n), now, 0, 0);
                        if (size_t(n) < kReadBuffer) {
                            break;
                        }
                    } else if (n == 0) {
                        fail("connection to " + target + " closed by the server", now);
                        break;
                    } else if (n == kIoError) {
                        fail("connection to " + target + ": " + last_socket_error(), now);
                        break;
                    } else {
                        break;
                    }
                }
            }
            if (state == State::Connected && cfg.inactivity_timeout_ms > 0 &&
                now - last_rx >= int64_t(cfg.inactivity_timeout_ms) * kMs) {
                fail("no data from " + target + " for " + std::to_string(cfg.inactivity_timeout_ms) + " ms",
                     now);
            }
        }
        tick(now);
    }
    if (state == State::Connected) {
        pipeline.count_disconnect();
        pipeline.post_event(ReceiverEventType::Disconnected, "stopped", monotonic_ns());
    }
}

void Receiver::Impl::run_udp() {
    connected.store(true);
    pipeline.count_connect();
    pipeline.post_event(ReceiverEventType::Connected, "udp " + udp.local_endpoint().to_string(),
                        monotonic_ns());
    while (!stop_requested.load(std::memory_order_acquire)) {
        send_commands_udp(monotonic_ns());
        PollItem items[2];
        items[0].socket = &wake.socket();
        items[0].want_read = true;
        items[1].socket = &udp;
        items[1].want_read = true;
        poll_sockets(items, 2, kMaxPollMs);
        if (items[0].readable) {
            wake.drain();
        }
        int64_t now = monotonic_ns();
        if (items[1].readable) {
            for (int i = 0; i < 256 && !stop_requested.load(std::memory_order_relaxed); ++i) {
                Endpoint from;
                long n = udp.recv_from(buffer.get(), kReadBuffer, &from);
                if (n <= 0) {
                    break;
                }
                now = monotonic_ns();
                // Per-sender framers: a frame split over datagrams is reassembled only with
                // the datagrams of the same sender.
                const uint64_t evictions = senders.evictions(), lost = senders.evicted_bytes();
                Framer& framer = senders.framer_for(from.ipv4, from.port);
                if (senders.evictions() != evictions) {
                    pipeline.count_sender_eviction(senders.evicted_bytes() - lost);
                }
                on_bytes(framer, buffer.get(), size_t(n), now, from.ipv4, from.port);
            }
        }
        tick(now);
    }
}

void Receiver::Impl::run_sim() {
    connected.store(true);
    pipeline.count_connect();
    pipeline.post_event(ReceiverEventType::Connected, "simulator", monotonic_ns());
    const int64_t start = monotonic_ns();
    SourceChunk chunk;
    bool have = source->next(chunk);
    bool ended = false;
    while (!stop_requested.load(std::memory_order_acquire)) {
        int64_t now = monotonic_ns();
        if (!have && !ended) {
            // A file source without looping has played out: like a server that closed.
            ended = true;
            connected.store(false);
            pipeline.count_disconnect();
            // A played capture says what it lost, as `decode` and `replay` do for the same file.
            pipeline.post_event(ReceiverEventType::Disconnected, "simulator source ended" + source->summary(),
                                now);
        }
        run_source_commands(now);
        if (have && now >= start + chunk.due_ns) {
            // A replayed UDP capture keeps its senders apart, as the live receiver did.
            const bool udp_sender = chunk.source_ipv4 != 0 || chunk.source_port != 0;
            Framer& framer =
                udp_sender ? senders.framer_for(chunk.source_ipv4, chunk.source_port) : stream_framer;
            on_bytes(framer, chunk.data, chunk.size, now, chunk.source_ipv4, chunk.source_port);
            source->streamed(chunk, now);
            have = source->next(chunk);
            tick(now);
            continue;
        }
        PollItem item;
        item.socket = &wake.socket();
        item.want_read = true;
        int64_t wake_at = have ? start + chunk.due_ns : now + kMaxPollMs * kMs;
        wake_at = std::min(wake_at, source->next_reply_ns());
        poll_sockets(&item, 1, poll_timeout(now, wake_at));
        if (item.readable) {
            wake.drain();
        }
        tick(monotonic_ns());
    }
    if (!ended) {
        pipeline.count_disconnect();
    }
}

void Receiver::Impl::run_relay() {
    bool had_roster = false;
    while (!stop_requested.load(std::memory_order_acquire)) {
        PollItem item;
        item.socket = &wake.socket();
        item.want_read = true;
        poll_sockets(&item, 1, kMaxPollMs);
        if (item.readable) {
            wake.drain();
        }
        int64_t now = monotonic_ns();
        // Bounded per wake-up like the socket reads; the ring itself bounds what can be waiting.
        for (int i = 0; i < 1024 && !stop_requested.load(std::memory_order_relaxed); ++i) {
            if (!relay_in.next(cfg.rotation_order, *relay_frame)) {
                break;
            }
            if (!had_roster) {
                had_roster = true;
                connected.store(true);
                pipeline.count_connect();
                pipeline.post_event(ReceiverEventType::Connected, "relay", now);
            }
            // Re-encoded into the bytes Axis would send: framer, decoder, mailboxes, stats, record
            // queue, the frame observer and the relay outbox see exactly what a socket would have
            // given them.
            relay_bytes.clear();
            encode_bvh(*relay_frame, relay_bytes);
            now = monotonic_ns();
            on_bytes(stream_framer, relay_bytes.data(), relay_bytes.size(), now, 0, 0);
        }
        tick(now);
    }
    if (had_roster) {
        pipeline.count_disconnect();
        pipeline.post_event(ReceiverEventType::Disconnected, "stopped", monotonic_ns());
    }
}

Receiver::Receiver() : impl_(new Impl) {}

Receiver::~Receiver() {
    stop();
}

bool Receiver::start(const ReceiverConfig& config, std::string* error) {
    Impl& d = *impl_;
    if (d.running.load()) {
        if (error) {
            *error = "receiver already running";
        }
        return false;
    }
    if (d.thread.joinable()) {
        d.thread.join();
    }
    d.cfg = config;
    clamp_to_limits(d.cfg);
    d.stop_requested.store(false);
    d.connected.store(false);
    d.bound_port.store(0);
    d.last_error.clear();
    if (!d.wake.socket().valid() && !d.wake.open(error)) {
        return false;
    }
    d.wake.drain();
    PipelineOptions po;
    po.max_avatars = d.cfg.max_avatars;
    po.stale_timeout_ms = d.cfg.stale_timeout_ms;
    po.record_frames = d.cfg.enable_record_queue ? size_t(d.cfg.record_queue_capacity) : 0;
    po.event_capacity = size_t(d.cfg.event_queue_capacity);
    po.observer = config.observer;
    po.relay = config.relay_out;
    d.pipeline.reset(po);
    if (!d.buffer) {
        d.buffer.reset(new uint8_t[kReadBuffer]);
    }
    d.stream_framer.reset();
    d.stream_framer.set_remote_sink(&RemoteChannel::sink, &d.remote);
    d.remote.reset();
    d.remote.set_timeout_ms(d.cfg.command_timeout_ms);
    d.command_out.clear();
    d.command_out_sent = 0;
    d.command_to = Endpoint{};
    d.udp.close();
    d.source.reset();

    switch (config.transport) {
    case Transport::Tcp:
        if (config.port == 0) {
            if (error) {
                *error = "TCP needs a server port";
            }
            return false;
        }
        break;
    case Transport::Udp: {
        Endpoint local;
        if (!resolve_host(config.host.empty() ? "0.0.0.0" : config.host, config.port, local, error)) {
            return false;
        }
        // Every address: IPv6 senders too, on one dual-stack socket where the system has IPv6.
        const bool any = !local.is_v6 && local.ipv4 == 0;
        if (!(any && d.udp.open_dual_stack(Socket::Type::Udp)) &&
            !d.udp.open(Socket::Type::Udp, error, local.is_v6)) {
            return false;
        }
        d.udp.set_receive_buffer(8 << 20);
        if (!d.udp.bind(local, error)) {
            d.udp.close();
            return false;
        }
        d.bound_port.store(d.udp.local_endpoint().port);
        d.senders.clear();
        d.senders.set_remote_sink(&RemoteChannel::sink, &d.remote);
        if (!config.command_host.empty() &&
            !resolve_host(config.command_host, config.command_port, d.command_to, error)) {
            d.udp.close();
            return false;
        }
        break;
    }
    case Transport::Simulated:
        d.senders.clear();
        if (!config.source) {
            if (error) {
                *error = "a simulated session needs a source (ReceiverConfig::source)";
            }
            return false;
        }
        d.source = config.source(error);
        if (!d.source) {
            return false;
        }
        break;
    case Transport::Relay:
        d.relay_in.reset(config.relay_authority);
        if (!d.relay_frame) {
            d.relay_frame.reset(new BvhFrame);
        }
        d.relay_bytes.reserve(2048);
        break;
    }
    if (!config.capture_path.empty() &&
        !d.capture.open(config.capture_path, capture_transport(config.transport), error)) {
        d.udp.close();
        return false;
    }
    d.last_tick_ns = 0;
    d.capture_failed.store(false);
    d.capture_frames.store(0);
    d.capture_marked = 0;
    // UDP is bound and the simulator open: they are "connected" from here on.
    d.connected.store(config.transport != Transport::Tcp && config.transport != Transport::Relay);
    d.running.store(true);
    d.thread = std::thread([&d] {
        d.run();
        d.running.store(false);
    });
    return true;
}

void Receiver::stop() {
    Impl& d = *impl_;
    if (!d.thread.joinable()) {
        return;
    }
    d.stop_requested.store(true, std::memory_order_release);
    d.wake.signal();
    d.thread.join();
    if (d.source) {
        d.source->close(); // a take still recording ends complete
    }
    d.udp.close();
    d.running.store(false);
    d.connected.store(false);
}

bool Receiver::running() const {
    return impl_->running.load();
}
bool Receiver::capture_failed() const {
    return impl_->capture_failed.load();
}
uint64_t Receiver::capture_frames() const {
    return impl_->capture_frames.load();
}
bool Receiver::connected() const {
    return impl_->connected.load();
}
uint16_t Receiver::bound_port() const {
    return impl_->bound_port.load();
}
bool Receiver::poll_event(ReceiverEvent& out) {
    return impl_->pipeline.poll_event(out);
}

std::vector<AvatarInfo> Receiver::avatars() const {
    std::vector<AvatarInfo> out;
    impl_->pipeline.avatars(out);
    return out;
}
void Receiver::avatars(std::vector<AvatarInfo>& out) const {
    impl_->pipeline.avatars(out);
}
bool Receiver::avatar(uint32_t avatar_index, AvatarInfo& out) const {
    return impl_->pipeline.avatar(avatar_index, out);
}
int64_t Receiver::find_avatar(std::string_view name) const {
    return impl_->pipeline.find_avatar(name);
}

bool Receiver::latest_bvh(uint32_t avatar_index, BvhFrame& out, FrameInfo* info) const {
    return impl_->pipeline.latest_bvh(avatar_index, out, info);
}
bool Receiver::latest_calc(uint32_t avatar_index, CalcFrame& out, FrameInfo* info) const {
    return impl_->pipeline.latest_calc(avatar_index, out, info);
}
bool Receiver::latest_calc_legacy(uint32_t avatar_index, LegacyCalcFrame& out, FrameInfo* info) const {
    return impl_->pipeline.latest_calc_legacy(avatar_index, out, info);
}
bool Receiver::pop_recorded(AnyFrame& out, FrameInfo* info) {
    return impl_->pipeline.pop_recorded(out, info);
}
bool Receiver::pop_recorded_raw(std::vector<uint8_t>& bytes, FrameInfo* info) {
    return impl_->pipeline.pop_recorded_raw(bytes, info);
}
size_t Receiver::recorded_pending() const {
    return impl_->pipeline.recorded_pending();
}
ReceiverStats Receiver::stats() const {
    return impl_->pipeline.stats();
}

void Receiver::push_relay_packet(int64_t sender, const uint8_t* data, size_t size) {
    Impl& d = *impl_;
    if (d.cfg.transport != Transport::Relay || !d.running.load(std::memory_order_acquire)) {
        return;
    }
    if (d.relay_in.push(sender, data, size)) {
        d.wake.signal();
    }
}

relay::InboxStats Receiver::relay_stats() const {
    return impl_->relay_in.stats();
}

int Receiver::relay_skeleton_kind() const {
    return impl_->relay_in.roster_skeleton_kind();
}

uint32_t Receiver::send_command(const RemoteRequest& request) {
    Impl& d = *impl_;
    const int64_t now = monotonic_ns();
    uint32_t index = d.remote.request(request, now);
    if (!d.running.load()) {
        RemoteChannel::Outgoing out;
        while (d.remote.take_outgoing(out)) {
            d.remote.fail(out.index, "the receiver is not running", now);
        }
    } else {
        d.wake.signal();
    }
    return index;
}
bool Receiver::poll_command_event(RemoteEvent& out) {
    return impl_->remote.poll(out);
}
RemoteStats Receiver::command_stats() const {
    return impl_->remote.stats();
}

} // namespace axis
