// PerformerFeed: what the consumers of a receiver session's performers (modifiers, XR publishers,
// recorders) read, on their thread. The live path copies the newest pose of an avatar that the
// session's PoseHub made on the receive thread (live/pose_hub.h), only when a newer frame came: a
// frame is posed once however many consumers read it, and never on the consumers' thread. The
// lossless path keeps every frame of a tapped avatar from the receiver's record queue, posed on
// the hub's skeleton.
//
//   axis::PerformerFeed feed;
//   feed.set_hub(hub);                            // each new receiver session
//   // live path (render frames): a copy only when the avatar has a newer frame
//   if (const axis::PerformerFrame* f = feed.latest(avatar)) use(f->pose);
//   // lossless path (every stream frame, for recorders):
//   int tap = feed.open_tap(avatar);              // allocates the tap's ring here, not later
//   feed.drain(receiver, &calc_taps);             // record queue -> rings of the tapped avatars
//   while (const axis::PerformerFrame* f = feed.next(tap)) record(*f);
//   feed.close_tap(tap);
//
// Not thread-safe: one thread (the main thread) uses a feed. Steady state never allocates.
#pragma once

#include "core/live/pose_hub.h"
#include "core/live/posed_frame.h"
#include "core/live/tap_set.h"
#include "core/net/frame_info.h"
#include "core/protocol/decoder.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace axis {

class Receiver;
class CalcTaps;

class PerformerFeed {
  public:
    // Frames a tap has room for at first; it grows to hold kRecordWindowSeconds of its avatar's
    // stream between two reads (core/net/record_window.h) before the oldest are lost (as a gap).
    static constexpr size_t kTapFrames = 512;

    PerformerFeed();
    ~PerformerFeed();

    // The session whose poses latest() reads and whose skeleton the taps pose on (nullptr: none).
    // Forgets cached frames and pending tap frames, which were the last session's; taps stay open.
    void set_hub(std::shared_ptr<const PoseHub> hub);
    // The hub's skeleton (Axis Studio's standard one without a hub).
    const SourceSkeleton& skeleton() const;

    // The newest posed BVH frame of `avatar` in the session; nullptr when none has arrived. The
    // pointer stays valid until the next call for the same avatar or set_hub(). A frame with no
    // news costs nothing, a new one a copy.
    const PerformerFrame* latest(int64_t avatar);

    // Lossless path. A tap sees every BVH frame of its avatar queued after it opened.
    int open_tap(uint32_t avatar);
    void close_tap(int tap);
    // Moves every frame of the receiver's record queue into the taps of its avatar (each frame is
    // decoded once, however many taps share the avatar), the Calc and legacy Calc frames into the
    // `calc` taps (live/calc_taps.h) when given. Frames nobody taps are dropped undecoded.
    void drain(Receiver& receiver, CalcTaps* calc = nullptr);
    // Same for one frame already popped from a record queue.
    void offer_recorded(const AnyFrame& frame, const FrameInfo& info);
    // The oldest frame of the tap not yet returned, or nullptr.
    const PerformerFrame* next(int tap);
    // Frames a tap lost because nobody called next() before its ring filled.
    uint64_t tap_overflows(int tap) const;

    // Tapped frames the lossless path turned into source poses on the caller's thread (Euler ->
    // quaternion + FK, once per frame however many taps share its avatar). The live path poses
    // nothing here: PoseHub::poses() counts its work.
    uint64_t decode_count() const { return decodes_; }

  private:
    struct Live;
    void clear();
    Live& live_slot(uint32_t avatar);

    std::shared_ptr<const PoseHub> hub_;
    uint64_t decodes_ = 0;
    std::vector<std::unique_ptr<Live>> live_;
    TapSet<PerformerFrame> taps_;
    std::unique_ptr<AnyFrame> recorded_;
    std::vector<uint8_t> record_bytes_;
};

} // namespace axis
