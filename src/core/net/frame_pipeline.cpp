#include "frame_pipeline.h"

#include "core/relay/relay_outbox.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace axis {

namespace {
template <class F> struct Entry {
    F frame;
    FrameInfo info;
};
constexpr int kKinds = 4;
constexpr int64_t kNsPerSecond = 1000000000;
constexpr int64_t kNever = -(int64_t(1) << 62); // "long ago", so the first report is never held back
// An avatar silent this long (or lost) gives up its slot when a new avatar finds none free.
// Streaming avatars send every 4-17 ms.
constexpr int64_t kSlotReuseMs = 100;

template <class F> void publish_frame(FrameMailbox<Entry<F>>& box, const F& frame, const FrameInfo& info) {
    Entry<F>& e = box.write_buffer();
    e.frame = frame;
    e.info = info;
    box.publish();
}

// The timing of one stream of an avatar (stats.h StreamStats): its fps window and the interval
// its jitter compares with.
struct StreamClock {
    int64_t last_receive_ns = 0;
    int64_t prev_interval_ns = -1; // -1: none since the stream (re)started
    bool window_open = false;      // false until the stream's first frame, and once lost
    int64_t window_start_ns = 0;
    uint64_t window_frames = 0;

    void restart() {
        prev_interval_ns = -1;
        window_open = false;
        window_frames = 0;
    }
};

void count_arrival(StreamStats& st, StreamClock& c, int64_t now_ns) {
    if (st.frames > 0 && c.window_open) {
        const int64_t interval = now_ns - c.last_receive_ns;
        if (c.prev_interval_ns >= 0) {
            const double d = double(interval - c.prev_interval_ns) / 1e6;
            st.jitter_ms += (std::fabs(d) - st.jitter_ms) / 16.0;
        }
        c.prev_interval_ns = interval;
    }
    ++st.frames;
    c.last_receive_ns = now_ns;
    if (!c.window_open) {
        // The window starts at this frame, so it counts the frames after it: N frames a second
        // read N fps, not N + 1 in the first window.
        c.window_open = true;
        c.window_start_ns = now_ns;
        c.window_frames = 0;
        return;
    }
    ++c.window_frames;
}

// On a frame: ends the fps window once it spans a second. Windows run from frame to frame, so a
// steady N Hz stream reads N fps exactly; ending one at a clock tick between two frames would
// read N - 1 (N - 1 frames in a second and a bit).
void close_window_on_frame(StreamStats& st, StreamClock& c, int64_t now_ns) {
    if (c.window_open && now_ns - c.window_start_ns >= kNsPerSecond) {
        st.fps = double(c.window_frames) * 1e9 / double(now_ns - c.window_start_ns);
        c.window_start_ns = now_ns;
        c.window_frames = 0;
    }
}

// On a clock tick: a stream silent for a second (the Calc broadcast switched off while BVH goes
// on) reads 0 fps and starts afresh with its next frame. Returns true when fps changed.
bool check_silence(StreamStats& st, StreamClock& c, int64_t now_ns) {
    if (!c.window_open || now_ns - c.last_receive_ns < kNsPerSecond) {
        return false;
    }
    st.fps = 0;
    c.restart();
    return true;
}
} // namespace

struct FramePipeline::Slot {
    std::atomic<int64_t> key{-1}; // avatar_index once the slot is in use
    FrameMailbox<Entry<BvhFrame>> bvh;
    FrameMailbox<Entry<CalcFrame>> calc;
    FrameMailbox<Entry<LegacyCalcFrame>> legacy;
    FrameMailbox<AvatarInfo> info_box;

    // Writer only.
    AvatarInfo info;
    bool have_index[kKinds] = {};
    uint32_t last_index[kKinds] = {};
    StreamClock motion_clock, calc_clock;

    StreamClock& clock_of(FrameKind kind) { return is_calc_kind(kind) ? calc_clock : motion_clock; }
};

FramePipeline::FramePipeline() = default;
FramePipeline::~FramePipeline() = default;

void FramePipeline::reset(const PipelineOptions& options) {
    // A reader on another thread must not see the slots being replaced.
    std::lock_guard<std::mutex> lock(reader_mutex_);
    std::lock_guard<std::mutex> events_lock(event_reader_mutex_);
    options_ = options;
    options_.max_avatars = std::clamp(options_.max_avatars, 1, kMaxAvatars);
    slots_.reset(new Slot[size_t(options_.max_avatars)]);
    slot_count_ = 0;
    published_slots_.store(0);
    if (!scratch_) {
        scratch_.reset(new AnyFrame());
    }
    totals_ = ReceiverStats{};
    framer_resyncs_seen_ = 0;
    pending_resyncs_ = 0;
    last_decode_error_event_ns_ = kNever;
    last_overflow_event_ns_ = kNever;
    events_.reset(options_.event_capacity ? options_.event_capacity : 1);
    record_.reset(options_.record_frames);
    pop_buffer_.reserve(8192);
    totals_box_.write_buffer() = totals_;
    totals_box_.publish();
    if (options_.observer) {
        options_.observer->begin_session(options_.max_avatars);
    }
}

FramePipeline::Slot* FramePipeline::find_slot(uint32_t avatar_index) const {
    int n = published_slots_.load(std::memory_order_acquire);
    for (int i = 0; i < n; ++i) {
        if (slots_[i].key.load(std::memory_order_acquire) == int64_t(avatar_index)) {
            return &slots_[i];
        }
    }
    return nullptr;
}

FramePipeline::Slot* FramePipeline::slot_for(uint32_t avatar_index, const AvatarName& name, int64_t now_ns) {
    for (int i = 0; i < slot_count_; ++i) {
        if (slots_[i].info.avatar_index == avatar_index) {
            Slot& s = slots_[i];
            if (!s.info.active || !(s.info.name == name)) {
                bool was_active = s.info.active;
                s.info.active = true;
                s.info.name = name;
                s.motion_clock.restart();
                s.calc_clock.restart();
                if (!was_active) {
                    post_avatar_event(ReceiverEventType::AvatarAdded, avatar_index, name, now_ns);
                }
            }
            return &s;
        }
    }
    Slot* free_slot = nullptr;
    const bool fresh = slot_count_ < options_.max_avatars;
    if (fresh) {
        free_slot = &slots_[slot_count_];
    } else {
        // All slots taken: the avatar silent the longest yields its slot if it is lost or has
        // been silent for longer than any streaming avatar is, so fake or departed avatars can
        // never lock a real one out.
        const int64_t reuse_ns =
            std::min<int64_t>(int64_t(options_.stale_timeout_ms), kSlotReuseMs) * 1000000;
        for (int i = 0; i < slot_count_; ++i) {
            Slot& c = slots_[i];
            if ((!c.info.active || now_ns - c.info.stats.last_receive_ns > reuse_ns) &&
                (!free_slot || c.info.stats.last_receive_ns < free_slot->info.stats.last_receive_ns)) {
                free_slot = &c;
            }
        }
        if (!free_slot) {
            ++totals_.avatars_dropped;
            return nullptr;
        }
        ++totals_.avatar_slots_reused;
        if (free_slot->info.active) {
            post_avatar_event(ReceiverEventType::AvatarLost, free_slot->info.avatar_index,
                              free_slot->info.name, now_ns);
        }
    }
    Slot& s = *free_slot;
    s.info = AvatarInfo{};
    s.info.avatar_index = avatar_index;
    s.info.name = name;
    s.info.active = true;
    for (int k = 0; k < kKinds; ++k) {
        s.have_index[k] = false;
        s.last_index[k] = 0;
    }
    s.motion_clock = StreamClock{};
    s.calc_clock = StreamClock{};
    // Readers check the avatar_index of what they read, so the old avatar's mailboxes are never
    // handed out as the new one's.
    s.key.store(int64_t(avatar_index), std::memory_order_release);
    if (fresh) {
        ++slot_count_;
        published_slots_.store(slot_count_, std::memory_order_release);
    }
    post_avatar_event(ReceiverEventType::AvatarAdded, avatar_index, name, now_ns);
    return &s;
}

void FramePipeline::publish_info(Slot& slot) {
    slot.info_box.write_buffer() = slot.info;
    slot.info_box.publish();
}

void FramePipeline::feed(Framer& framer, const uint8_t* data, size_t size, int64_t now_ns) {
    const FramerStats before = framer.stats();
    framer.feed(data, size);
    RawFrame raw;
    for (;;) {
        uint64_t resyncs = framer.stats().resyncs;
        bool got = framer.next(raw);
        // Resyncs found while looking for this frame belong to its avatar.
        pending_resyncs_ += framer.stats().resyncs - resyncs;
        if (!got) {
            break;
        }
        handle(raw, now_ns);
    }
    const FramerStats& after = framer.stats();
    totals_.bytes += after.bytes - before.bytes;
    totals_.resyncs += after.resyncs - before.resyncs;
    totals_.bytes_skipped += after.bytes_skipped - before.bytes_skipped;
    totals_.command_packets += after.command_packets - before.command_packets;
    publish_totals();
}

void FramePipeline::handle(const RawFrame& raw, int64_t now_ns) {
    AnyFrame& f = *scratch_;
    ++totals_.frames;
    if (!decode(raw, f, nullptr)) {
        ++totals_.decode_errors;
        if (now_ns - last_decode_error_event_ns_ >= kNsPerSecond) {
            last_decode_error_event_ns_ = now_ns;
            std::string error;
            decode(raw, f, &error); // again, for the text; rare by construction (once a second)
            post_event(ReceiverEventType::Error, "cannot decode a frame: " + error, now_ns);
        }
        return;
    }
    const uint32_t index = f.avatar_index();
    const AvatarName* name = nullptr;
    switch (f.kind) {
    case FrameKind::Bvh:
    case FrameKind::BvhString:
        name = &f.bvh.avatar_name;
        break;
    case FrameKind::Calc:
        name = &f.calc.avatar_name;
        break;
    case FrameKind::CalcLegacy:
        name = &f.legacy.avatar_name;
        break;
    }
    Slot* slot = slot_for(index, *name, now_ns);
    if (!slot) {
        return;
    }
    AvatarStats& st = slot->info.stats;
    StreamStats& stream = stream_of(st, f.kind);
    StreamClock& clock = slot->clock_of(f.kind);
    const int k = int(f.kind);
    if (f.kind != FrameKind::BvhString) {
        // Each kind has its own frame counter: BVH and Calc frames interleave without a gap.
        uint32_t fi = f.frame_index();
        if (slot->have_index[k] && fi > slot->last_index[k]) {
            stream.frames_missing += fi - slot->last_index[k] - 1;
        }
        slot->have_index[k] = true;
        slot->last_index[k] = fi;
        stream.last_frame_index = fi;
    }
    stream.kind = f.kind;
    count_arrival(stream, clock, now_ns);
    close_window_on_frame(stream, clock, now_ns);
    ++st.frames;
    st.bytes += raw.size;
    st.resyncs += pending_resyncs_;
    pending_resyncs_ = 0;
    st.last_receive_ns = now_ns;
    slot->info.last_kind = f.kind;

    FrameInfo info;
    info.kind = f.kind;
    info.avatar_index = index;
    info.receive_ns = now_ns;
    info.sequence = st.frames;
    switch (f.kind) {
    case FrameKind::Bvh:
    case FrameKind::BvhString:
        publish_frame(slot->bvh, f.bvh, info);
        if (options_.observer) {
            options_.observer->on_bvh_frame(int(slot - slots_.get()), f.bvh, info);
        }
        if (options_.relay) {
            options_.relay->publish(f.bvh);
        }
        break;
    case FrameKind::Calc:
        publish_frame(slot->calc, f.calc, info);
        break;
    case FrameKind::CalcLegacy:
        publish_frame(slot->legacy, f.legacy, info);
        break;
    }
    publish_info(*slot);

    if (record_.enabled() && !record_.push(info, raw.data, raw.size)) {
        ++totals_.record_overflows;
        if (now_ns - last_overflow_event_ns_ >= kNsPerSecond) {
            last_overflow_event_ns_ = now_ns;
            char text[96];
            std::snprintf(text, sizeof text, "record queue full: %llu frame(s) dropped so far",
                          static_cast<unsigned long long>(totals_.record_overflows));
            post_event(ReceiverEventType::Error, text, now_ns);
        }
    }
}

void FramePipeline::tick(int64_t now_ns) {
    const int64_t stale_ns = int64_t(options_.stale_timeout_ms) * 1000000;
    for (int i = 0; i < slot_count_; ++i) {
        Slot& s = slots_[i];
        if (!s.info.active) {
            continue;
        }
        bool changed = check_silence(s.info.stats.motion, s.motion_clock, now_ns);
        changed |= check_silence(s.info.stats.calc, s.calc_clock, now_ns);
        if (now_ns - s.info.stats.last_receive_ns > stale_ns) {
            s.info.active = false;
            s.info.stats.motion.fps = 0;
            s.info.stats.calc.fps = 0;
            s.motion_clock.restart();
            s.calc_clock.restart();
            changed = true;
            post_avatar_event(ReceiverEventType::AvatarLost, s.info.avatar_index, s.info.name, now_ns);
        }
        if (changed) {
            publish_info(s);
        }
    }
    publish_totals();
}

void FramePipeline::post_avatar_event(ReceiverEventType type, uint32_t avatar_index, const AvatarName& name,
                                      int64_t now_ns) {
    ReceiverEvent ev;
    ev.type = type;
    ev.avatar_index = avatar_index;
    ev.avatar_name = name;
    ev.time_ns = now_ns;
    if (!events_.push(ev)) {
        ++totals_.event_overflows;
    }
}

void FramePipeline::post_event(ReceiverEventType type, std::string_view message, int64_t now_ns) {
    ReceiverEvent ev;
    ev.type = type;
    ev.time_ns = now_ns;
    ev.set_message(message);
    if (!events_.push(ev)) {
        ++totals_.event_overflows;
    }
}

void FramePipeline::count_connect() {
    ++totals_.connects;
}
void FramePipeline::count_disconnect() {
    ++totals_.disconnects;
}
void FramePipeline::count_sender_eviction(uint64_t bytes_lost) {
    ++totals_.senders_evicted;
    totals_.bytes_skipped += bytes_lost;
}
void FramePipeline::set_thread_cpu_ns(int64_t ns) {
    totals_.thread_cpu_ns = ns;
}

void FramePipeline::publish_totals() {
    totals_box_.write_buffer() = totals_;
    totals_box_.publish();
}

bool FramePipeline::poll_event(ReceiverEvent& out) {
    std::lock_guard<std::mutex> lock(event_reader_mutex_);
    return events_.pop(out);
}

void FramePipeline::avatars(std::vector<AvatarInfo>& out) const {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    out.clear();
    int n = published_slots_.load(std::memory_order_acquire);
    for (int i = 0; i < n; ++i) {
        if (const AvatarInfo* info = slots_[i].info_box.read()) {
            out.push_back(*info);
        }
    }
}

bool FramePipeline::avatar(uint32_t avatar_index, AvatarInfo& out) const {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    Slot* s = find_slot(avatar_index);
    const AvatarInfo* info = s ? s->info_box.read() : nullptr;
    if (!info || info->avatar_index != avatar_index) { // a recycled slot, not yet republished
        return false;
    }
    out = *info;
    return true;
}

int64_t FramePipeline::find_avatar(std::string_view name) const {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    int n = published_slots_.load(std::memory_order_acquire);
    for (int i = 0; i < n; ++i) {
        const AvatarInfo* info = slots_[i].info_box.read();
        if (info && info->name.view() == name) {
            return int64_t(info->avatar_index);
        }
    }
    return -1;
}

namespace {
template <class Box, class F> bool read_latest(Box& box, uint32_t avatar_index, F& out, FrameInfo* info) {
    const auto* e = box.read();
    // A frame of an earlier avatar in a recycled slot must not be returned as this one's.
    if (!e || e->info.avatar_index != avatar_index) {
        return false;
    }
    out = e->frame;
    if (info) {
        *info = e->info;
    }
    return true;
}
} // namespace

bool FramePipeline::latest_bvh(uint32_t avatar_index, BvhFrame& out, FrameInfo* info) const {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    Slot* s = find_slot(avatar_index);
    return s && read_latest(s->bvh, avatar_index, out, info);
}

bool FramePipeline::latest_calc(uint32_t avatar_index, CalcFrame& out, FrameInfo* info) const {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    Slot* s = find_slot(avatar_index);
    return s && read_latest(s->calc, avatar_index, out, info);
}

bool FramePipeline::latest_calc_legacy(uint32_t avatar_index, LegacyCalcFrame& out, FrameInfo* info) const {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    Slot* s = find_slot(avatar_index);
    return s && read_latest(s->legacy, avatar_index, out, info);
}

bool FramePipeline::pop_recorded_raw(std::vector<uint8_t>& bytes, FrameInfo* info) {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    FrameInfo fi;
    if (!record_.pop(fi, bytes)) {
        return false;
    }
    if (info) {
        *info = fi;
    }
    return true;
}

bool FramePipeline::pop_recorded(AnyFrame& out, FrameInfo* info) {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    FrameInfo fi;
    if (!record_.pop(fi, pop_buffer_)) {
        return false;
    }
    if (info) {
        *info = fi;
    }
    RawFrame raw{fi.kind, pop_buffer_.data(), pop_buffer_.size()};
    return decode(raw, out, nullptr);
}

size_t FramePipeline::recorded_pending() const {
    return record_.frames();
}

ReceiverStats FramePipeline::stats() const {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    const ReceiverStats* s = totals_box_.read();
    return s ? *s : ReceiverStats{};
}

} // namespace axis
