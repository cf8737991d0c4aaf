// PoseHub: the live layer's end of the receive thread. It owns the session's performer skeleton
// (kind + rotation order, fixed for the session: a change is a new session with a new hub), poses
// every BVH frame onto it exactly once, on the receive thread, into a mailbox per pipeline slot,
// and runs the rigs retargeted there (live/rig_table.h) right after, from that same pose. Readers
// take the newest pose of an avatar without ever making the receive thread wait.
//
//   auto hub = std::make_shared<axis::PoseHub>(axis::SourceSkeleton::standard(kind, order), rigs);
//   axis::ReceiverConfig config;  config.observer = hub;   // one hub per receiver session
//   receiver.start(config);
//   // any thread, e.g. each render frame (copies only when there is a newer frame):
//   if (hub->latest(avatar, known_sequence, frame) == axis::LatestPose::Fresh) use(frame.pose);
//
// Threading: begin_session from the receiver's owner thread while no writer runs (Receiver::start);
// on_bvh_frame from the writer thread only; latest() and poses() from any thread (readers serialise
// among themselves; the writer never takes their lock).
#pragma once

#include "core/live/posed_frame.h"
#include "core/live/rig_table.h"
#include "core/net/frame_observer.h"
#include "core/retarget/source_skeleton.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

namespace axis {

enum class LatestPose {
    None,      // no BVH frame of that avatar in this session yet
    Unchanged, // the newest is the sequence the caller already has: nothing was copied
    Fresh,     // a newer one: copied into the caller's frame
};

class PoseHub final : public FrameObserver {
  public:
    // `rigs` (may be null) lives across sessions: its rigs keep their jobs over a restart.
    explicit PoseHub(const SourceSkeleton& skeleton, std::shared_ptr<RigTable> rigs = nullptr);
    ~PoseHub() override;
    PoseHub(const PoseHub&) = delete;
    PoseHub& operator=(const PoseHub&) = delete;

    // Any thread: fixed for the hub's life.
    const SourceSkeleton& skeleton() const { return skeleton_; }

    // FrameObserver. begin_session forgets the last session's poses (a reader gets None until the
    // new session's first frame of the avatar) and restarts the rigs' writer state.
    void begin_session(int slots) override;
    void on_bvh_frame(int slot, const BvhFrame& frame, const FrameInfo& info) override;

    // Any thread: the newest posed frame of `avatar`, unless its sequence is `known_sequence`
    // (sequences start at 1, so 0 asks for any). Never hands out the pose of another avatar that
    // held the same slot before.
    LatestPose latest(uint32_t avatar, uint64_t known_sequence, PerformerFrame& out) const;
    // Any thread: frames posed so far by this hub (every BVH frame of every avatar, each once).
    uint64_t poses() const { return poses_.load(std::memory_order_relaxed); }

  private:
    struct Slot;

    const SourceSkeleton skeleton_;
    const std::shared_ptr<RigTable> rigs_;
    std::unique_ptr<Slot[]> slots_;
    int slot_count_ = 0; // changed by begin_session only, under reader_mutex_
    std::atomic<uint64_t> poses_{0};
    mutable std::mutex reader_mutex_; // serialises readers (FrameMailbox); the writer never takes it
};

} // namespace axis
