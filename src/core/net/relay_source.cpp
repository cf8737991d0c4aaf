#include "relay_source.h"

#include "core/base/clock.h"
#include "core/net/socket.h"
#include "core/protocol/encoder.h"

namespace axis {

bool RelaySource::open(std::string*) {
    frame_.reset(new BvhFrame);
    bytes_.reserve(2048);
    return true;
}

bool RelaySource::wait(const Socket& wake, int64_t) {
    // push_relay_packet signals the wake-up socket for each queued pose, so that is all to wait on.
    PollItem item;
    item.socket = &wake;
    item.want_read = true;
    poll_sockets(&item, 1, kMaxWaitMs);
    return item.readable;
}

void RelaySource::read(ByteSink& sink, const std::atomic<bool>& stop) {
    // Bounded per wake-up like the socket reads; the inbox's ring bounds what can be waiting.
    for (int i = 0; i < 1024 && !stop.load(std::memory_order_relaxed); ++i) {
        if (!inbox_.next(order_, *frame_)) {
            break;
        }
        if (!had_roster_) {
            had_roster_ = true;
            sink.on_connected("relay", monotonic_ns());
        }
        bytes_.clear();
        encode_bvh(*frame_, bytes_);
        sink.on_bytes(bytes_.data(), bytes_.size(), monotonic_ns(), 0, 0);
    }
}

void RelaySource::end(ByteSink& sink, int64_t now_ns) {
    if (had_roster_) {
        sink.on_disconnected("stopped", now_ns);
    }
}

} // namespace axis
