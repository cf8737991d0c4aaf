// CalcTaps: the lossless Calc path. Each tap is a bounded ring of every Calc frame (Axis Studio's
// and Axis Neuron's legacy ones) of one avatar, filled from the receiver's record queue
// (PerformerFeed::drain hands it the Calc frames of the same pass that feeds the BVH taps) and
// read by a logger or a CSV export at its own pace. The newest-value mailbox
// (Receiver::latest_calc) keeps only the newest frame, so a reader slower than the stream loses
// frames there; here it loses none until a ring fills, and then the oldest are overwritten and
// counted in overflows(), never silently.
//
//   axis::CalcTaps taps;
//   int tap = taps.open(avatar);                 // allocates the ring here, not later
//   feed.drain(receiver, &taps);                 // record queue -> BVH taps and Calc taps
//   while (const axis::CalcTapFrame* f = taps.next(tap)) log(*f);
//   taps.close(tap);
//
// Not thread-safe: one thread (the main thread) uses it. Steady state never allocates.
#pragma once

#include "core/net/frame_info.h"
#include "core/protocol/calc_frame.h"
#include "core/protocol/decoder.h"
#include "tap_set.h"

#include <cstdint>
#include <variant>

namespace axis {

// One Calc frame as it was received: which kind (info.kind) decides the member of `frame`.
struct CalcTapFrame {
    FrameInfo info; // avatar, receive time, the receiver's per-avatar sequence
    std::variant<CalcFrame, LegacyCalcFrame> frame;

    const CalcFrame* calc() const { return std::get_if<CalcFrame>(&frame); }
    const LegacyCalcFrame* legacy() const { return std::get_if<LegacyCalcFrame>(&frame); }
    uint32_t frame_index() const { return calc() ? calc()->frame_index : legacy()->frame_index; }
};

inline int64_t receive_time_ns(const CalcTapFrame& frame) {
    return frame.info.receive_ns;
}

class CalcTaps {
  public:
    // Frames a tap holds between two reads by default: over 8 s at 60 Hz, 2 s at 240 Hz.
    static constexpr size_t kDefaultFrames = 512;

    // A tap sees every Calc frame of `avatar` offered after it opened. Returns its id (>= 0).
    int open(uint32_t avatar, size_t capacity = kDefaultFrames) { return taps_.open(avatar, capacity); }
    void close(int tap) { taps_.close(tap); }
    bool is_open(int tap) const { return taps_.is_open(tap); }
    // Taps open now: what shows that a closed tap (a freed script handle) costs nothing more.
    size_t open_count() const { return taps_.open_count(); }
    // The avatar of an open tap, or -1.
    int64_t avatar(int tap) const { return taps_.avatar(tap); }
    // Whether any open tap wants this avatar's Calc frames (the drain decodes only those).
    bool wants(uint32_t avatar) const { return taps_.wants(avatar); }
    // Copies a decoded Calc or legacy Calc frame into every tap of its avatar; other kinds are
    // ignored. When a ring is full its oldest frame is overwritten and counted.
    void offer(const AnyFrame& frame, const FrameInfo& info);
    // The oldest frame of the tap not yet returned, or nullptr. Valid until the next offer().
    const CalcTapFrame* next(int tap) { return taps_.next(tap); }
    // Frames waiting in the tap.
    size_t pending(int tap) const { return taps_.pending(tap); }
    // Frames the tap lost because nobody read them before its ring filled.
    uint64_t overflows(int tap) const { return taps_.overflows(tap); }
    // Frames copied into taps since this CalcTaps was made, one per tap a frame went to: it stops
    // growing when no open tap wants the stream's avatars.
    uint64_t queued() const { return queued_; }
    // Forgets every pending frame (a new receiver session); taps stay open, overflows stay counted.
    void clear() { taps_.clear(); }

  private:
    TapSet<CalcTapFrame> taps_;
    uint64_t queued_ = 0;
};

} // namespace axis
