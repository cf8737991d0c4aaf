// PerformerFrame: one BVH frame of one avatar posed onto the session's performer skeleton (Euler ->
// quaternions -> FK), with the identity a consumer needs to tell frames apart and place them in
// time. The live path poses every frame once on the receive thread (live/pose_hub.h); the lossless
// path poses the frames it taps from the record queue (live/performer_feed.h). Both pose with
// pose_frame(), so the two give the same pose for the same frame.
#pragma once

#include "core/net/frame_info.h"
#include "core/protocol/bvh_frame.h"
#include "core/protocol/timecode.h"
#include "core/retarget/prop_pose.h"
#include "core/retarget/source_pose.h"
#include "core/retarget/source_skeleton.h"

#include <cstdint>
#include <optional>

namespace axis {

struct PerformerFrame {
    uint64_t sequence = 0; // the receiver's per-avatar sequence (FrameInfo::sequence)
    int64_t receive_ns = 0;
    uint32_t frame_index = 0;
    std::optional<Timecode> timecode;
    SourcePose pose;
    // The frame's rigid bodies (generation C props), for the prop nodes: each reads its own here.
    PropPoses props;

    double receive_s() const { return double(receive_ns) * 1e-9; }
};

// For TapSet's record window.
inline int64_t receive_time_ns(const PerformerFrame& frame) {
    return frame.receive_ns;
}

// Fills `out` from `frame` (as the receiver saw it: `info`), posed onto `skeleton`. No allocation.
inline void pose_frame(const SourceSkeleton& skeleton, const BvhFrame& frame, const FrameInfo& info,
                       PerformerFrame& out) {
    out.sequence = info.sequence;
    out.receive_ns = info.receive_ns;
    // String frames carry no frame index: their per-avatar sequence counts the same way.
    out.frame_index = frame.kind == FrameKind::BvhString ? uint32_t(info.sequence) : frame.frame_index;
    out.timecode = frame.timecode;
    pose_from_frame(skeleton, frame, out.pose);
    out.props.assign(frame.gen_c);
}

} // namespace axis
