// RigTable: retargeting on the receive thread. A consumer that shows each newest frame as it is (no
// render-time interpolation) hands its configured Retargeter over as a RigJob, with the parts of
// the live rig its retarget reads (Retargeter::given_reads(), e.g. a Root above the Hips) as they
// are now; the receive thread then retargets every BVH frame of the job's avatar right after
// decoding its source pose, and the consumer takes the newest result without copying it. What is
// left on the consumer's thread (Godot's main thread) is writing the bones. When those rig parts
// move, the consumer makes a new job (or retargets on its own thread while they keep moving).
//
//   // consumer thread, once per setup change (allocates):
//   int rig = table.open();                          // -1 when kCapacity rigs are open
//   auto job = std::make_shared<axis::RigJob>();     // avatar, retargeter, ...
//   table.set_job(rig, job, axis::monotonic_ns());
//   // consumer thread, each render frame (never allocates, never waits):
//   if (const axis::RigPose* p = table.latest(rig, axis::monotonic_ns())) write(p->pose);
//   table.close(rig);
//
// Threading: one writer thread (the receive thread, through PoseHub, live/pose_hub.h). Each open
// rig has one consumer thread at a time, which calls set_job/latest; open/close from any thread.
// Neither side waits for the other: jobs go to the writer and poses come back through triple
// buffers (FrameMailbox).
#pragma once

#include "core/base/frame_mailbox.h"
#include "core/net/frame_info.h"
#include "core/retarget/one_euro_filter.h"
#include "core/retarget/retargeter.h"

#include <atomic>
#include <cstdint>
#include <memory>

namespace axis {

// What the writer thread does with each frame of one avatar for one rig. Not changed once handed
// to set_job() (the writer reads it without a lock); a change is a new job.
struct RigJob {
    // The retargeter is set up against the session's skeleton (PoseHub::skeleton()): a skeleton
    // change is a new session, after which the consumer makes a new job.
    uint32_t avatar = 0;
    Retargeter retargeter;
    UndrivenBones undriven = UndrivenBones::Reference;
    // One-Euro filtering of each stream frame before the retarget, at its receive time: here the
    // filter sees every frame, not only those a render frame happens to pick up.
    bool filter_enabled = false;
    OneEuroParams filter;
    // With UndrivenBones::Given: the parts of the rig's pose that retargeter.given_reads() names, as
    // the consumer last read them (the rest is ignored). The consumer makes a new job when they change.
    TargetPose given;
};

// One stream frame retargeted by a rig's job.
struct RigPose {
    uint64_t job_id = 0;   // which job made it (RigTable::set_job's answer)
    uint64_t sequence = 0; // the stream frame's FrameInfo::sequence
    int64_t receive_ns = 0;
    uint32_t frame_index = 0;
    TargetPose pose; // local and global of every target bone (undriven ones: see RigJob::undriven)
};

class RigTable {
  public:
    static constexpr int kCapacity = 256;

    RigTable();
    ~RigTable();
    RigTable(const RigTable&) = delete;
    RigTable& operator=(const RigTable&) = delete;

    // ---- consumer side ----
    // Any thread: claims a free rig, or -1 when kCapacity are open.
    int open();
    // Any thread (the rig's consumer, or after it): stops its job and frees the rig.
    void close(int rig);
    // The rig's consumer: from the next frame of job->avatar on, the writer runs this job (nullptr:
    // none). Returns the id the job's poses carry. Frees the previous job here or on the writer
    // thread, whichever drops it last. `now_ns`: the receiver's clock (monotonic_ns()).
    uint64_t set_job(int rig, std::shared_ptr<const RigJob> job, int64_t now_ns);
    // The rig's consumer: the newest pose of the rig's current job, or nullptr before its first
    // frame. The pointer stays valid, and the pose unchanged, until the next latest() of the rig.
    // A rig nobody took a pose of for kIdleNs (an inactive modifier, a rig not processed) costs
    // the writer nothing: it skips the rig until the next latest(), which answers nullptr then,
    // since the newest pose may be old (the consumer does the frame itself), and until the writer
    // has retargeted a frame again: never a pose from before the frames it skipped.
    const RigPose* latest(int rig, int64_t now_ns);
    static constexpr int64_t kIdleNs = 250'000'000;

    // ---- writer side (one thread) ----
    // Retargets `pose` (the frame `info` posed onto the session's `skeleton`) for every rig whose
    // job follows info.avatar_index. No allocation once each rig's output buffers have the job's
    // bone count.
    void run(const FrameInfo& info, uint32_t frame_index, const SourceSkeleton& skeleton,
             const SourcePose& pose);
    // Retargets run() did so far (all rigs), for stats.
    uint64_t runs() const { return runs_.load(std::memory_order_relaxed); }
    // Not thread-safe: call while no writer runs (a new receiver session). Forgets the writer's
    // filter state so that a new session's first frame does not filter against the last one, and
    // the last session's poses: latest() answers nullptr until the new session retargeted a frame.
    void restart_writer();

  private:
    struct Rig;
    Rig* rig(int index) const;
    static void publish_no_pose(Rig& r);

    std::unique_ptr<Rig[]> rigs_;
    std::atomic<int> high_water_{0}; // rigs [0, high_water_) have been opened at least once
    std::atomic<uint64_t> next_job_id_{1};
    std::atomic<uint64_t> runs_{0};
};

} // namespace axis
