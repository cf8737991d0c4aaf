// Per-avatar reception statistics and the avatar list entry the receiver publishes.
#pragma once

#include "core/protocol/avatar_name.h"
#include "core/protocol/frame_kind.h"

#include <cstdint>

namespace axis {

struct AvatarStats {
    uint64_t frames = 0;         // frames received
    uint64_t frames_missing = 0; // sum of forward gaps in frame_index (binary frames)
    uint64_t bytes = 0;          // bytes of this avatar's frames
    uint64_t resyncs = 0;        // framer resyncs seen just before this avatar's frames
    uint64_t decode_errors = 0;
    double fps = 0;              // frames per second over the last full second
    double jitter_ms = 0;        // inter-arrival jitter, RFC 3550 style (|D| smoothed by 1/16)
    int64_t last_receive_ns = 0; // monotonic_ns() of the newest frame
    uint32_t last_frame_index = 0;
};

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
