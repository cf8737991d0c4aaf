#include "remote_channel.h"

#include "core/base/clock.h"
#include "core/remote/remote_message.h"

#include <algorithm>
#include <chrono>

namespace axis {

namespace {
// Indices start at a different value each run so that replies meant for a previous session
// (or another client of the same Axis Studio) are unlikely to match.
uint32_t first_index() {
    uint64_t t = uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
    uint32_t x = uint32_t(t ^ (t >> 32)) * 2654435761u;
    return x ? x : 1;
}

double wall_seconds() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
} // namespace

RemoteChannel::RemoteChannel() : tracker_(first_index()) {}

void RemoteChannel::set_timeout_ms(int ms) {
    std::lock_guard<std::mutex> lock(mutex_);
    tracker_.set_timeout_ms(ms);
}

void RemoteChannel::reset() {
    std::lock_guard<std::mutex> lock(mutex_);
    const int timeout = tracker_.timeout_ms();
    tracker_ = RequestTracker(first_index());
    tracker_.set_timeout_ms(timeout);
    outbox_.clear();
    replies_.clear();
    notifies_.clear();
}

void RemoteChannel::push_events() {
    for (RemoteEvent& ev : scratch_) {
        if (ev.stage == RemoteStage::Notify) {
            if (notifies_.size() >= kMaxNotifies) {
                notifies_.pop_front();
                ++notifies_dropped_;
            }
            notifies_.push_back({seq_++, std::move(ev)});
            continue;
        }
        if (replies_.size() >= kMaxEvents) {
            // Drop the oldest step on the way (Response, Progress); a final event only if all are.
            auto victim = std::find_if(replies_.begin(), replies_.end(), [](const Queued& q) {
                return q.event.stage == RemoteStage::Response || q.event.stage == RemoteStage::Progress;
            });
            replies_.erase(victim != replies_.end() ? victim : replies_.begin());
            ++replies_dropped_;
        }
        replies_.push_back({seq_++, std::move(ev)});
    }
    scratch_.clear();
}

uint32_t RemoteChannel::request(const RemoteRequest& request, int64_t now_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    uint32_t index = tracker_.add(request.command, now_ns);
    if (index == 0) {
        // Too many pending: report under an Index that is not in use, so the caller can match it.
        tracker_.count_send_failure();
        RemoteEvent ev;
        ev.id = 0;
        ev.stage = RemoteStage::SendFailed;
        ev.command = request.command;
        ev.code = -1;
        ev.message = "too many requests waiting for a reply";
        scratch_.push_back(std::move(ev));
        push_events();
        return 0;
    }
    std::string json, error;
    Outgoing out;
    out.index = index;
    if (!build_request_json(request, index, wall_seconds(), json, &error) ||
        !encode_remote_message(json, out.bytes)) {
        tracker_.fail(index, error.empty() ? "request too long" : error, now_ns, scratch_);
        push_events();
        return index;
    }
    outbox_.push_back(std::move(out));
    return index;
}

bool RemoteChannel::poll(RemoteEvent& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (replies_.empty() && notifies_.empty()) {
        return false;
    }
    const bool reply =
        notifies_.empty() || (!replies_.empty() && replies_.front().seq < notifies_.front().seq);
    std::deque<Queued>& queue = reply ? replies_ : notifies_;
    out = std::move(queue.front().event);
    queue.pop_front();
    return true;
}

RemoteStats RemoteChannel::stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    RemoteStats s = tracker_.stats();
    s.replies_dropped = replies_dropped_;
    s.notifies_dropped = notifies_dropped_;
    return s;
}

bool RemoteChannel::take_outgoing(Outgoing& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (outbox_.empty()) {
        return false;
    }
    out = std::move(outbox_.front());
    outbox_.pop_front();
    return true;
}

void RemoteChannel::fail(uint32_t index, std::string_view why, int64_t now_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    tracker_.fail(index, why, now_ns, scratch_);
    push_events();
}

void RemoteChannel::on_json(std::string_view json, int64_t now_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    tracker_.on_message(json, now_ns, scratch_);
    push_events();
}

void RemoteChannel::on_message(const uint8_t* message, size_t size, int64_t now_ns) {
    if (scan_remote_message(message, size).status != RemoteScan::Message) {
        std::lock_guard<std::mutex> lock(mutex_);
        tracker_.count_malformed("a damaged 0xD4DF message frame");
        return;
    }
    on_json(remote_message_json(message, size), now_ns);
}

void RemoteChannel::tick(int64_t now_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tracker_.pending() == 0) {
        return;
    }
    tracker_.expire(now_ns, scratch_);
    push_events();
}

void RemoteChannel::sink(void* channel, const uint8_t* message, size_t size) {
    static_cast<RemoteChannel*>(channel)->on_message(message, size, monotonic_ns());
}

} // namespace axis
