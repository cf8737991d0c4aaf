#include "receiver.h"

#include "core/base/clock.h"
#include "core/io/capture_file.h"
#include "core/net/byte_source.h"
#include "core/net/frame_pipeline.h"
#include "core/net/relay_source.h"
#include "core/net/sender_table.h"
#include "core/net/socket.h"
#include "core/net/tcp_source.h"
#include "core/net/udp_source.h"
#include "core/relay/relay_outbox.h"
#include "core/remote/remote_channel.h"

#include <atomic>
#include <ctime>
#include <thread>

namespace axis {

namespace {

constexpr int64_t kMs = 1000000;

int64_t thread_cpu_ns() {
    timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) {
        return 0;
    }
    return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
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

// The receiver is its source's sink: what a source reads goes through the capture and the
// framing here, whatever the source.
struct Receiver::Impl final : ByteSink {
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

    std::unique_ptr<ByteSource> source; // made and opened by start(), read by the thread
    Framer stream_framer;               // the one stream of a connection or a simulator
    SenderTable senders;                // UDP senders (live or replayed): one framer each, bounded
    CaptureWriter capture;
    int64_t last_tick_ns = 0;

    // Remote control: requests from any thread, sent by the source and answered on the network
    // thread.
    RemoteChannel remote;

    relay::RelayInbox relay_in; // Relay: packets from the main thread, read by a RelaySource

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

    // ByteSink, network thread.
    void on_bytes(const uint8_t* data, size_t size, int64_t now, uint32_t ip, uint16_t port) override {
        bool written = false;
        if (capture.is_open()) {
            written = capture.write(now, ip, port, data, size);
            capture_checked(written, now);
        }
        Framer* framer = &stream_framer;
        if (ip != 0 || port != 0) {
            // Per-sender framers: a frame split over datagrams is reassembled only with the
            // datagrams of the same sender.
            const uint64_t evictions = senders.evictions(), lost = senders.evicted_bytes();
            framer = &senders.framer_for(ip, port);
            if (senders.evictions() != evictions) {
                pipeline.count_sender_eviction(senders.evicted_bytes() - lost);
            }
        }
        const uint64_t before = framer->stats().frames;
        pipeline.feed(*framer, data, size, now);
        if (written) {
            // A frame completed by these bytes is in the file once these bytes reach the OS (earlier
            // chunks of it were written too, or the capture would have failed before).
            capture_marked += framer->stats().frames - before;
            capture.mark(capture_marked);
            capture_frames.store(capture.durable_mark(), std::memory_order_relaxed);
        }
    }
    void on_new_stream(int64_t now) override {
        stream_framer.reset();
        if (capture.is_open()) { // readers reset their framers here too
            capture_checked(capture.write_boundary(now), now);
        }
    }
    void on_connected(std::string_view what, int64_t now) override {
        connected.store(true);
        pipeline.count_connect();
        pipeline.post_event(ReceiverEventType::Connected, what, now);
    }
    void on_disconnected(std::string_view why, int64_t now) override {
        connected.store(false);
        pipeline.count_disconnect();
        if (!why.empty()) {
            pipeline.post_event(ReceiverEventType::Disconnected, why, now);
        }
    }
    void on_error(std::string_view text, int64_t now) override {
        pipeline.post_event(ReceiverEventType::Error, text, now);
    }

    // The one loop, whatever the source: send what is asked, wait, read what came.
    void run() {
        source->begin(*this, monotonic_ns());
        while (!stop_requested.load(std::memory_order_acquire)) {
            const int64_t now = monotonic_ns();
            source->send(remote, now);
            if (source->wait(wake.socket(), now)) {
                wake.drain();
            }
            source->read(*this, stop_requested);
            tick(monotonic_ns());
        }
        source->end(*this, monotonic_ns());
        connected.store(false);
        pipeline.set_thread_cpu_ns(thread_cpu_ns());
        pipeline.publish_totals();
        if (capture.is_open()) {
            capture_checked(capture.close(), monotonic_ns());
            capture_frames.store(capture.durable_mark(), std::memory_order_relaxed);
        }
    }

    // Owner thread: this session's source, not yet opened (except by a factory), or null.
    std::unique_ptr<ByteSource> make_source(std::string* error) {
        switch (cfg.transport) {
        case Transport::Tcp:
            return std::make_unique<TcpSource>(cfg);
        case Transport::Udp:
            return std::make_unique<UdpSource>(cfg);
        case Transport::Simulated:
            if (!cfg.source) {
                if (error) {
                    *error = "a simulated session needs a source (ReceiverConfig::source)";
                }
                return nullptr;
            }
            return cfg.source(error);
        case Transport::Relay:
            relay_in.reset(cfg.relay_authority);
            return std::make_unique<RelaySource>(relay_in, cfg.rotation_order);
        }
        return nullptr;
    }
};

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
    d.stream_framer.reset();
    d.stream_framer.set_remote_sink(&RemoteChannel::sink, &d.remote);
    d.senders.clear();
    d.senders.set_remote_sink(&RemoteChannel::sink, &d.remote);
    d.remote.reset();
    d.remote.set_timeout_ms(d.cfg.command_timeout_ms);

    d.source = d.make_source(error);
    if (!d.source || !d.source->open(error)) {
        d.source.reset();
        return false;
    }
    if (!config.capture_path.empty() &&
        !d.capture.open(config.capture_path, capture_transport(config.transport), error)) {
        d.source->close();
        d.source.reset();
        return false;
    }
    d.bound_port.store(d.source->bound_port());
    d.last_tick_ns = 0;
    d.capture_failed.store(false);
    d.capture_frames.store(0);
    d.capture_marked = 0;
    // A bound UDP port and an open simulator are "connected" from here on; TCP and the relay once
    // a connection or a stage's first pose arrives.
    d.connected.store(d.source->connected());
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
    d.source->close(); // a simulator's take still recording ends complete; a socket closes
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
