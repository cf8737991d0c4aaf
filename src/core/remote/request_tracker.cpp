#include "request_tracker.h"

#include <algorithm>

namespace axis {

namespace {
double ms_between(int64_t from_ns, int64_t to_ns) {
    return double(to_ns - from_ns) / 1e6;
}
} // namespace

std::string_view to_string(RemoteStage stage) {
    switch (stage) {
    case RemoteStage::Response:
        return "response";
    case RemoteStage::Progress:
        return "progress";
    case RemoteStage::Result:
        return "result";
    case RemoteStage::NoReply:
        return "no_reply";
    case RemoteStage::SendFailed:
        return "send_failed";
    case RemoteStage::Notify:
        return "notify";
    }
    return "unknown";
}

RequestTracker::Pending* RequestTracker::find(uint32_t index) {
    for (Pending& p : pending_) {
        if (p.index == index) {
            return &p;
        }
    }
    return nullptr;
}

void RequestTracker::erase(uint32_t index) {
    pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                  [index](const Pending& p) { return p.index == index; }),
                   pending_.end());
}

uint32_t RequestTracker::add(std::string_view command, int64_t now_ns) {
    if (pending_.size() >= kMaxPending) {
        return 0;
    }
    uint32_t index;
    do {
        index = next_index_++;
    } while (index == 0 || find(index));
    pending_.push_back({index, std::string(command), now_ns, now_ns, {}, stats_.malformed});
    ++stats_.requests;
    return index;
}

void RequestTracker::fail(uint32_t index, std::string_view why, int64_t now_ns,
                          std::vector<RemoteEvent>& out) {
    Pending* p = find(index);
    if (!p) {
        return;
    }
    RemoteEvent ev;
    ev.id = index;
    ev.stage = RemoteStage::SendFailed;
    ev.command = p->command;
    ev.code = -1;
    ev.message = std::string(why);
    ev.elapsed_ms = ms_between(p->sent_ns, now_ns);
    out.push_back(std::move(ev));
    ++stats_.send_failures;
    erase(index);
}

void RequestTracker::on_message(std::string_view json, int64_t now_ns, std::vector<RemoteEvent>& out) {
    RemoteReply reply;
    std::string why;
    if (!parse_remote_message(json, reply, &why)) {
        ++stats_.malformed;
        last_rejected_ = why.empty() ? std::string("not a valid message") : why;
        return;
    }
    if (reply.type == RemoteReplyType::Notify) {
        RemoteEvent ev;
        ev.stage = RemoteStage::Notify;
        ev.notify = reply.notify;
        ev.take_dir = reply.take_dir;
        ev.take_name = reply.take_name;
        ev.suffix = reply.suffix;
        ev.message = reply.message;
        out.push_back(std::move(ev));
        ++stats_.notifies;
        return;
    }
    if (reply.type != RemoteReplyType::Response && reply.type != RemoteReplyType::Progress &&
        reply.type != RemoteReplyType::Result) {
        ++stats_.unknown;
        return;
    }
    Pending* p = reply.index ? find(*reply.index) : nullptr;
    if (!p || p->command != reply.command) {
        ++stats_.unmatched;
        return;
    }
    ++stats_.replies;
    p->last_ns = now_ns;
    RemoteEvent ev;
    ev.id = p->index;
    ev.command = p->command;
    ev.elapsed_ms = ms_between(p->sent_ns, now_ns);
    switch (reply.type) {
    case RemoteReplyType::Response:
        ev.stage = RemoteStage::Response;
        break;
    case RemoteReplyType::Progress:
        ev.stage = RemoteStage::Progress;
        ev.extra_type = reply.extra_type;
        if (reply.extra_type == "PreparePoses") {
            p->poses = reply.poses;
        }
        ev.poses = p->poses;
        ev.pose = reply.pose;
        ev.value =
            reply.extra_type == "PreparePose" ? reply.countdown.value_or(0) : reply.progress.value_or(0);
        break;
    default:
        ev.stage = RemoteStage::Result;
        ev.code = reply.code.value_or(-1);
        ev.message = reply.message;
        break;
    }
    const bool final = ev.stage == RemoteStage::Result;
    out.push_back(std::move(ev));
    if (final) {
        erase(reply.index.value());
    }
}

void RequestTracker::expire(int64_t now_ns, std::vector<RemoteEvent>& out) {
    const int64_t limit = int64_t(timeout_ms_) * 1000000;
    for (size_t i = 0; i < pending_.size();) {
        Pending& p = pending_[i];
        if (now_ns - p.last_ns < limit) {
            ++i;
            continue;
        }
        RemoteEvent ev;
        ev.id = p.index;
        ev.stage = RemoteStage::NoReply;
        ev.command = p.command;
        ev.code = -1;
        ev.message = "no reply within " + std::to_string(timeout_ms_) + " ms";
        if (stats_.malformed > p.malformed_at) {
            // Something came back but could not be read: say why, not just "no reply".
            ev.message = "no valid reply within " + std::to_string(timeout_ms_) +
                         " ms: " + std::to_string(stats_.malformed - p.malformed_at) +
                         " message(s) rejected meanwhile, the last because of: " + last_rejected_;
        }
        ev.elapsed_ms = ms_between(p.sent_ns, now_ns);
        out.push_back(std::move(ev));
        ++stats_.timeouts;
        pending_.erase(pending_.begin() + long(i));
    }
}

} // namespace axis
