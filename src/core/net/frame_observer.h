// FrameObserver: the hook through which a layer above net/ (live/pose_hub.h) sees every BVH frame on
// the receive thread, right after it was decoded and before the next one is read. net/ knows only
// this interface, so the network layer depends on nothing that poses or retargets.
#pragma once

#include "core/net/frame_info.h"
#include "core/protocol/bvh_frame.h"

namespace axis {

class FrameObserver {
  public:
    virtual ~FrameObserver() = default;

    // The receiver's owner thread, in Receiver::start (FramePipeline::reset), while no writer runs:
    // a new session with `slots` avatar slots. May allocate; every buffer the steady state needs
    // is allocated here.
    virtual void begin_session(int slots) = 0;
    // The writer thread: one decoded BVH frame (binary or string) of the avatar that holds pipeline
    // slot `slot` (0 .. slots - 1; a slot passes to another avatar when it is recycled, and
    // info.avatar_index says whose frame it is). Must neither block nor allocate.
    virtual void on_bvh_frame(int slot, const BvhFrame& frame, const FrameInfo& info) = 0;
};

} // namespace axis
