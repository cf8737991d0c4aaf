// Per-avatar reception statistics and the avatar list entry the receiver publishes.
#pragma once

#include "core/protocol/avatar_name.h"
#include "core/protocol/frame_kind.h"

#include <cstdint>

namespace axis {

// One kind of data of an avatar: its motion (BVH frames, binary or string) or its Calc frames
// (Axis Studio's or Axis Neuron's). Kept apart because Axis Studio sends both for the same avatar
// on one connection: counted together, a 60 Hz avatar read "120 fps" and its inter-arrival jitter
// was half a frame period.
struct StreamStats {
    uint64_t frames = 0;
    uint64_t frames_missing = 0;     // sum of forward gaps in frame_index (binary frames)
    double fps = 0;                  // frames per second, over the frames of the last second or so;
                                     // 0 after a second without a frame
    double jitter_ms = 0;            // inter-arrival jitter, RFC 3550 style (|D| smoothed by 1/16)
    uint32_t last_frame_index = 0;   // of the newest binary frame
    FrameKind kind = FrameKind::Bvh; // of the newest frame
};

struct AvatarStats {
    uint64_t frames = 0;  // frames of every kind
    uint64_t bytes = 0;   // bytes of this avatar's frames
    uint64_t resyncs = 0; // framer resyncs seen just before this avatar's frames
    uint64_t decode_errors = 0;
    int64_t last_receive_ns = 0; // monotonic_ns() of the newest frame of any kind
    StreamStats motion;          // BVH: what "fps" means to a user
    StreamStats calc;
};

// The stream a frame kind belongs to.
inline bool is_calc_kind(FrameKind kind) {
    return kind == FrameKind::Calc || kind == FrameKind::CalcLegacy;
}
inline StreamStats& stream_of(AvatarStats& stats, FrameKind kind) {
    return is_calc_kind(kind) ? stats.calc : stats.motion;
}

struct AvatarInfo {
    uint32_t avatar_index = 0;
    AvatarName name;
    FrameKind last_kind = FrameKind::Bvh;
    bool active = false; // false once lost (stale_timeout without a frame)
    AvatarStats stats;
};

// Totals for the whole receiver.
struct ReceiverStats {
    uint64_t bytes = 0;
    uint64_t frames = 0;
    uint64_t resyncs = 0;
    uint64_t bytes_skipped = 0;
    uint64_t command_packets = 0;
    uint64_t decode_errors = 0;
    uint64_t connects = 0; // successful connects (TCP) / binds (UDP) / simulator starts
    uint64_t disconnects = 0;
    uint64_t record_overflows = 0;    // frames the record queue had to drop (never silent)
    uint64_t event_overflows = 0;     // events dropped because nobody drained the event queue
    uint64_t avatars_dropped = 0;     // frames of avatars beyond max_avatars (all slots busy)
    uint64_t avatar_slots_reused = 0; // a lost or long-silent avatar's slot went to a new avatar
    uint64_t senders_evicted = 0;     // UDP senders beyond SenderTable's capacity replaced the oldest
    int64_t thread_cpu_ns = 0;        // CPU time used by the network thread so far
};

} // namespace axis
