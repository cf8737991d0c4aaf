// RigSource: what a RigDriver asks of the receiver it drives a rig from, so that the driver holds the
// whole rig-job policy without knowing the engine: the receiver's rig table (the receive thread's
// route) and its newest decoded frame of an avatar (the caller's-thread route). AxisMocapReceiver
// is one in Godot; in the tests, a core Receiver or FramePipeline with a PerformerFeed.
//
// Threading: every method is called on the driver's thread (Godot's main thread).
#pragma once

#include "core/live/performer_feed.h"
#include "core/live/rig_table.h"

#include <cstdint>
#include <memory>

namespace axis {

class RigSource {
  public:
    // The table whose rigs the receive thread retargets. Another table (another receiver) is
    // another owner: the driver gives its rig back to the old one and opens one in the new one.
    virtual const std::shared_ptr<RigTable>& rig_table() = 0;
    // The newest frame of `avatar` decoded onto the performer skeleton, or nullptr. Valid until the
    // next call.
    virtual const PerformerFrame* latest_frame(int64_t avatar) = 0;

  protected:
    ~RigSource() = default; // not owned through this interface
};

} // namespace axis
