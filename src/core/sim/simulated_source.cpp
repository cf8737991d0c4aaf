#include "simulated_source.h"

#include "core/base/clock.h"
#include "core/net/socket.h"
#include "core/remote/remote_channel.h"
#include "core/sim/capture_source.h"

#include <algorithm>

namespace axis {

bool SimulatedSource::open(const SimulatorConfig& config, std::string* error) {
    open_ = false;
    if (!sim_.open(config, error)) {
        return false;
    }
    commands_.configure(config.commands, &sim_, CaptureTransport::Simulated);
    requests_.reset();
    capture_ = config.source == SimSource::Capture;
    open_ = true;
    return true;
}

bool SimulatedSource::next(SourceChunk& chunk) {
    if (!sim_.next(*batch_)) {
        return false;
    }
    chunk.due_ns = batch_->due_ns;
    chunk.data = batch_->bytes.data();
    chunk.size = batch_->bytes.size();
    chunk.source_ipv4 = batch_->source_ipv4;
    chunk.source_port = batch_->source_port;
    return true;
}

void SimulatedSource::streamed(const SourceChunk& chunk, int64_t now_ns) {
    commands_.on_stream(chunk.data, chunk.size, now_ns);
}

void SimulatedSource::request(const uint8_t* data, size_t size, int64_t now_ns) {
    requests_.feed(data, size);
    std::string_view json;
    while (requests_.next(json)) {
        commands_.handle(json, now_ns);
    }
}

bool SimulatedSource::replies(int64_t now_ns, std::vector<uint8_t>& out) {
    return commands_.take(now_ns, out);
}

int64_t SimulatedSource::next_reply_ns() const {
    return commands_.next_due_ns();
}

std::string SimulatedSource::summary() const {
    return capture_ ? damage_summary(sim_.capture_stats()) : std::string();
}

bool SimulatedSource::open(std::string* error) {
    if (!open_ && error) {
        *error = "the simulated source is not open";
    }
    return open_;
}

void SimulatedSource::begin(ByteSink& sink, int64_t now_ns) {
    sink.on_connected("simulator", now_ns);
    start_ns_ = monotonic_ns();
    have_ = next(chunk_);
    ended_ = false;
}

bool SimulatedSource::wait(const Socket& wake, int64_t now_ns) {
    if (have_ && now_ns >= start_ns_ + chunk_.due_ns) {
        return false; // a chunk is due: read it without sleeping
    }
    PollItem item;
    item.socket = &wake;
    item.want_read = true;
    const int64_t wake_at = have_ ? start_ns_ + chunk_.due_ns : now_ns + int64_t(kMaxWaitMs) * 1000000;
    poll_sockets(&item, 1, wait_ms(now_ns, std::min(wake_at, next_reply_ns())));
    return item.readable;
}

void SimulatedSource::read(ByteSink& sink, const std::atomic<bool>&) {
    const int64_t now = monotonic_ns();
    // Replies come down the stream between frames, as from a connection.
    if (replies(now, replies_)) {
        sink.on_bytes(replies_.data(), replies_.size(), now, 0, 0);
    }
    if (have_ && now >= start_ns_ + chunk_.due_ns) {
        sink.on_bytes(chunk_.data, chunk_.size, now, chunk_.source_ipv4, chunk_.source_port);
        streamed(chunk_, now);
        have_ = next(chunk_);
    }
    if (!have_ && !ended_) {
        // A file source without looping has played out: like a server that closed.
        ended_ = true;
        sink.on_disconnected("simulator source ended" + summary(), now);
    }
}

void SimulatedSource::send(RemoteChannel& remote, int64_t now_ns) {
    RemoteChannel::Outgoing out;
    while (remote.take_outgoing(out)) {
        request(out.bytes.data(), out.bytes.size(), now_ns);
    }
}

void SimulatedSource::end(ByteSink& sink, int64_t now_ns) {
    if (!ended_) {
        sink.on_disconnected("", now_ns); // stopped by its owner: counted, no event
    }
}

void SimulatedSource::close() {
    commands_.close();
}

ByteSourceFactory simulated_source(const SimulatorConfig& config) {
    return [config](std::string* error) -> std::unique_ptr<ByteSource> {
        auto source = std::make_unique<SimulatedSource>();
        if (!source->open(config, error)) {
            return nullptr;
        }
        return source;
    };
}

} // namespace axis
