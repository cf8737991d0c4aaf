// RigDriver: the one place that decides how a frame reaches a rig's bones. Each modification pass
// (AxisMocapModifier3D's) calls drive() once; it takes one of exactly two routes and says which:
//
//   - Route::ReceiveThread: the receive thread retargeted the frame (live/rig_table.h) and the pass
//     only writes the bones. Taken when the shown pose is each newest frame as it is (no
//     render-time interpolation), the rig parts the retarget reads (Retargeter::given_reads())
//     have held still for kRigStableFrames passes, and the table has a free rig.
//   - Route::CallerThread: the fallback. The newest frame goes through a PoseStream (filter,
//     render-time resampling) and is retargeted here, on the caller's thread.
//
// Both give the same pose bit for bit for the same frame (the job is a copy of the caller's
// retargeter, started from the same given rig parts).
//
//   driver.configure(bone_count, filter, filter_enabled, delay_s); // each setup (allocates)
//   each pass: const RigDriver::Drive d = driver.drive(in);        // never allocates once a job runs
//              if (d.pose) write_bones(*d.pose);
//   driver.release();                                              // gives the rig back
//
// Threading: one thread (the caller's, Godot's main thread) uses a driver.
#pragma once

#include "core/retarget/one_euro_filter.h"
#include "core/retarget/pose_stream.h"
#include "core/retarget/retargeter.h"
#include "rig_source.h"

#include <cstdint>
#include <memory>

namespace axis {

enum class Route {
    None,          // no frame of the avatar yet: nothing to write
    ReceiveThread, // the rig table's pose (RigTable::latest)
    CallerThread,  // retargeted in drive(), through the PoseStream
};

// What one pass knows, read by the caller this pass.
struct DriveInput {
    RigSource* source = nullptr;
    int64_t avatar = -1;                      // the followed avatar, -1: none
    const SourceSkeleton* skeleton = nullptr; // the performer skeleton `retargeter` was set up with
    const Retargeter* retargeter = nullptr;   // set up; the job is a copy of it
    UndrivenBones undriven = UndrivenBones::Reference;
    bool receive_thread = true; // the user's switch (AxisMocapModifier3D.retarget_on_receive_thread)
    // The rig's pose as read this pass, at least the parts given_reads() names (animations and
    // earlier modifiers move them); nullptr when retargeter->reads_given(undriven) is false (the
    // caller asks once per pass, as it decides whether to read the rig at all).
    const TargetPose* given = nullptr;
    int64_t now_ns = 0; // monotonic_ns(): the render time and the rig table's clock
};

class RigDriver {
  public:
    // A job is a copy of the retargeter (it allocates): handed only for a setup that held still
    // this many passes, so that a rig whose root an animation moves every frame stays on the
    // caller's route instead of making a job a frame.
    static constexpr int kRigStableFrames = 8;

    struct Drive {
        Route route = Route::None;
        const TargetPose* pose = nullptr; // what to write; valid until the next drive(). Null: None
    };

    RigDriver() = default;
    ~RigDriver() { release(); }
    RigDriver(const RigDriver&) = delete;
    RigDriver& operator=(const RigDriver&) = delete;

    // A new setup: the stream's filter and interpolation delay, the rig's bone count. Forgets the
    // stream and the last result, and stops the job. Allocates.
    void configure(int bone_count, const OneEuroParams& filter, bool filter_enabled, double delay_s);
    // The retargeter or the undriven-bones policy changed (same bones): the job no longer matches
    // and the last result is recomputed.
    void setup_changed();
    // The receive thread stops this rig's job; a new one is handed once the setup held still for
    // kRigStableFrames passes again.
    void drop_job();
    // drop_job(), and the rig goes back to its table.
    void release();

    Drive drive(const DriveInput& in);

    // The rig this driver holds in its table, -1: none (for tests and stats).
    int rig_slot() const { return slot_; }
    bool has_job() const { return job_id_ != 0; }
    // Jobs handed to a table so far: each is a copy of the retargeter (it allocates), so a setup
    // that keeps changing must not make one per pass (for tests and stats).
    uint64_t jobs_handed() const { return jobs_handed_; }
    double delay() const { return stream_.delay(); }

  private:
    // The pose the receive thread made with this setup's job, or nullptr when the pass falls back.
    const TargetPose* from_receive_thread(const DriveInput& in, bool given_moved);
    bool hand_job(const DriveInput& in, const std::shared_ptr<RigTable>& table);
    Drive on_caller_thread(const DriveInput& in, bool reads_given, bool given_moved);
    bool owned_by(const std::shared_ptr<RigTable>& table) const;
    void give_back_rig(); // closes slot_ in its table, while that table lives

    PoseStream stream_; // per-rig filtering and render-time resampling of the shared pose
    OneEuroParams filter_;
    TargetPose given_;          // the rig parts the retarget reads, as last seen
    TargetPose output_;         // the caller's route's result
    bool output_valid_ = false; // output_ is the retarget of the stream's current frame
    int64_t avatar_ = -1;

    // The table holding slot_: weak, as a rig never keeps its receiver's table alive. Compared by
    // owner (control block), so that a new table at a freed one's address is another owner.
    std::weak_ptr<RigTable> owner_;
    int slot_ = -1;
    uint64_t job_id_ = 0; // the job running on the receive thread for this setup, 0: none
    uint64_t jobs_handed_ = 0;
    int stable_passes_ = 0; // passes since the setup (or the given parts) last changed
};

} // namespace axis
