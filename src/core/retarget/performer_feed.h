// PerformerFeed: the one owner of the performer's skeleton (kind + rotation order) and of the
// decoded source poses of every avatar a Receiver hears. Every consumer of an avatar (modifiers,
// XR publishers, recorders) takes the same decoded frame, so Euler -> quaternion and FK run once
// per stream frame per avatar, whatever the number of consumers.
//
//   axis::PerformerFeed feed;
//   feed.set_skeleton(axis::SourceSkeleton::standard(kind, order));
//   // live path (render frames): decodes only when the avatar's mailbox sequence changed
//   if (const axis::PerformerFrame* f = feed.latest(receiver, avatar)) use(f->pose);
//   // lossless path (every stream frame, for recorders):
//   int tap = feed.open_tap(avatar);              // allocates the tap's ring here, not later
//   feed.drain(receiver, &calc_taps);             // record queue -> rings of the tapped avatars
//   while (const axis::PerformerFrame* f = feed.next(tap)) record(*f);
//   feed.close_tap(tap);
//
// Not thread-safe: one thread (the main thread) uses a feed. Steady state never allocates.
#pragma once

#include "core/net/frame_info.h"
#include "core/net/posed_frame.h"
#include "core/net/tap_set.h"
#include "core/protocol/decoder.h"
#include "core/protocol/timecode.h"
#include "source_pose.h"
#include "source_skeleton.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace axis {

class Receiver;
class CalcTaps;

// One stream frame of one avatar, decoded onto the performer skeleton.
struct PerformerFrame {
    uint64_t sequence = 0; // the receiver's per-avatar sequence (FrameInfo::sequence)
    int64_t receive_ns = 0;
    uint32_t frame_index = 0;
    std::optional<Timecode> timecode;
    SourcePose pose;

    double receive_s() const { return double(receive_ns) * 1e-9; }
};

// For TapSet's record window.
inline int64_t receive_time_ns(const PerformerFrame& frame) {
    return frame.receive_ns;
}

class PerformerFeed {
  public:
    // Frames a tap has room for at first; it grows to hold kRecordWindowSeconds of its avatar's
    // stream between two reads (core/net/record_window.h) before the oldest are lost (as a gap).
    static constexpr size_t kTapFrames = 512;

    PerformerFeed();
    ~PerformerFeed();

    // A different skeleton drops every cached pose (they were decoded with the old one).
    void set_skeleton(const SourceSkeleton& skeleton);
    const SourceSkeleton& skeleton() const { return skeleton_; }
    // Bumps whenever the skeleton changes.
    uint64_t revision() const { return revision_; }
    // Forgets cached frames and pending tap frames (a new receiver session); taps stay open. The
    // skeleton is handed to the receiver again by the next latest().
    void clear();

    // The newest BVH frame of `avatar`, decoded; nullptr when none has arrived. The pointer stays
    // valid until the next call for the same avatar, set_skeleton() or clear(). Hands the skeleton
    // to the receiver, whose thread then decodes every frame (Receiver::set_pose_skeleton): here,
    // a new frame costs a copy, and a frame with no news costs nothing. Use one feed per receiver.
    const PerformerFrame* latest(Receiver& receiver, int64_t avatar);
    // Hands the skeleton to the receiver (Receiver::set_pose_skeleton) unless it has it already:
    // latest() does it; a consumer that never calls latest() (RigTable rigs) calls it at start.
    void hand_skeleton(Receiver& receiver);
    // Same, from a mailbox value the caller read (for callers without a Receiver, e.g. tests).
    const PerformerFrame* offer_latest(const BvhFrame& frame, const FrameInfo& info);

    // Lossless path. A tap sees every BVH frame of its avatar queued after it opened.
    int open_tap(uint32_t avatar);
    void close_tap(int tap);
    // Moves every frame of the receiver's record queue into the taps of its avatar (each frame is
    // decoded once, however many taps share the avatar), the Calc and legacy Calc frames into the
    // `calc` taps (core/net/calc_taps.h) when given. Frames nobody taps are dropped undecoded.
    void drain(Receiver& receiver, CalcTaps* calc = nullptr);
    // Same for one frame already popped from a record queue.
    void offer_recorded(const AnyFrame& frame, const FrameInfo& info);
    // The oldest frame of the tap not yet returned, or nullptr.
    const PerformerFrame* next(int tap);
    // Frames a tap lost because nobody called next() before its ring filled.
    uint64_t tap_overflows(int tap) const;

    // Stream frames turned into source poses so far (Euler -> quaternion + FK, each once), live and
    // lossless paths, whether the receive thread or this feed did the decoding.
    uint64_t decode_count() const { return decodes_; }
    // The part of decode_count() decoded by the feed itself, on its caller's thread: the lossless
    // path, and live frames decoded before the receive thread had the current skeleton.
    uint64_t local_decode_count() const { return local_decodes_; }

  private:
    struct Live;
    void decode(const BvhFrame& frame, const FrameInfo& info, PerformerFrame& out);
    static void set_identity(FrameKind kind, uint32_t frame_index, const std::optional<Timecode>& timecode,
                             const FrameInfo& info, PerformerFrame& out);
    Live& live_slot(uint32_t avatar);

    SourceSkeleton skeleton_;
    uint64_t revision_ = 1;
    uint64_t decodes_ = 0;
    uint64_t local_decodes_ = 0;
    const Receiver* handed_ = nullptr; // the receiver that has skeleton revision handed_revision_
    uint64_t handed_revision_ = 0;
    std::unique_ptr<PosedFrame> posed_;
    std::vector<std::unique_ptr<Live>> live_;
    TapSet<PerformerFrame> taps_;
    std::unique_ptr<BvhFrame> scratch_;
    std::unique_ptr<AnyFrame> recorded_;
    std::vector<uint8_t> record_bytes_;
};

} // namespace axis
