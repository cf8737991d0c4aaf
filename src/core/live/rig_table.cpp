#include "rig_table.h"

namespace axis {

namespace {
// A job as the writer sees it: the job and the id its poses carry.
struct HandedJob {
    std::shared_ptr<const RigJob> job;
    uint64_t id = 0;
};
} // namespace

struct RigTable::Rig {
    std::atomic<bool> open{false};
    FrameMailbox<HandedJob> jobs; // consumer -> writer
    FrameMailbox<RigPose> poses;  // writer -> consumer
    uint64_t job_id = 0;          // consumer only: the job set last (0: none)
    // When the consumer last set a job or took a pose (its clock); the writer skips idle rigs.
    std::atomic<int64_t> taken_ns{0};
    // Writer only: the filter state of the job it belongs to, and its scratch pose.
    uint64_t filter_job = 0;
    // Writer only: the newest pose published is a "skipped" mark (job_id 0), not a retarget.
    bool skip_marked = false;
    PoseFilter filter;
    SourcePose filtered;
};

// Writer side: the newest pose becomes one of no job, which latest() never returns, until the next
// retarget of the rig.
void RigTable::publish_no_pose(Rig& r) {
    r.poses.write_buffer().job_id = 0;
    r.poses.publish();
    r.skip_marked = true;
}

RigTable::RigTable() : rigs_(new Rig[kCapacity]) {}

RigTable::~RigTable() = default;

RigTable::Rig* RigTable::rig(int index) const {
    return index >= 0 && index < kCapacity ? &rigs_[size_t(index)] : nullptr;
}

int RigTable::open() {
    for (int i = 0; i < kCapacity; ++i) {
        bool expected = false;
        if (!rigs_[size_t(i)].open.load(std::memory_order_relaxed) &&
            rigs_[size_t(i)].open.compare_exchange_strong(expected, true, std::memory_order_acq_rel)) {
            rigs_[size_t(i)].job_id = 0;
            int seen = high_water_.load(std::memory_order_relaxed);
            while (seen < i + 1 &&
                   !high_water_.compare_exchange_weak(seen, i + 1, std::memory_order_acq_rel)) {
            }
            return i;
        }
    }
    return -1;
}

void RigTable::close(int index) {
    Rig* r = rig(index);
    if (r == nullptr || !r->open.load(std::memory_order_acquire)) {
        return;
    }
    set_job(index, nullptr, 0);
    r->open.store(false, std::memory_order_release);
}

uint64_t RigTable::set_job(int index, std::shared_ptr<const RigJob> job, int64_t now_ns) {
    Rig* r = rig(index);
    if (r == nullptr) {
        return 0;
    }
    r->taken_ns.store(now_ns, std::memory_order_relaxed);
    const uint64_t id = job ? next_job_id_.fetch_add(1, std::memory_order_relaxed) : 0;
    HandedJob& handed = r->jobs.write_buffer();
    handed.job = std::move(job); // drops the job this buffer held two hand-overs ago
    handed.id = id;
    r->jobs.publish();
    r->job_id = id;
    return id;
}

const RigPose* RigTable::latest(int index, int64_t now_ns) {
    Rig* r = rig(index);
    if (r == nullptr || r->job_id == 0) {
        return nullptr;
    }
    const int64_t before = r->taken_ns.exchange(now_ns, std::memory_order_relaxed);
    const RigPose* pose = r->poses.read();
    if (now_ns - before > kIdleNs) {
        return nullptr; // away long enough for the writer to have paused: the newest may be old
    }
    // A pose of an earlier job (or of the rig's previous owner) is never shown.
    return pose != nullptr && pose->job_id == r->job_id ? pose : nullptr;
}

void RigTable::run(const FrameInfo& info, uint32_t frame_index, const SourceSkeleton& skeleton,
                   const SourcePose& pose) {
    const int count = high_water_.load(std::memory_order_acquire);
    for (int i = 0; i < count; ++i) {
        Rig& r = rigs_[size_t(i)];
        if (!r.open.load(std::memory_order_acquire)) {
            continue;
        }
        const HandedJob* handed = r.jobs.read();
        if (handed == nullptr || !handed->job || handed->job->avatar != info.avatar_index) {
            continue;
        }
        if (info.receive_ns - r.taken_ns.load(std::memory_order_relaxed) > kIdleNs) {
            // Nobody takes its poses (an inactive modifier): no work for nobody. Once per idle
            // spell, a pose of no job goes out, so that the consumer, back, never takes the pose
            // from before the frames skipped here for the newest (a render frame before the next
            // stream frame would show it).
            if (!r.skip_marked) {
                publish_no_pose(r);
            }
            continue;
        }
        const RigJob& job = *handed->job;
        const SourcePose* source = &pose;
        if (job.filter_enabled) {
            if (r.filter_job != handed->id) {
                r.filter.configure(job.filter);
                r.filter_job = handed->id;
            }
            r.filtered = pose;
            r.filter.apply(skeleton, r.filtered, double(info.receive_ns) * 1e-9);
            source = &r.filtered;
        }
        RigPose& out = r.poses.write_buffer();
        const int bones = job.retargeter.bone_count();
        if (int(job.given.local.size()) == bones) {
            // The rig's pose as the consumer read it, every frame, as the consumer's own path fills
            // its output from the rig before each retarget: the same input, the same result.
            out.pose.local = job.given.local; // no allocation once the buffer has the bone count
            out.pose.global.resize(size_t(bones));
        } else if (out.job_id != handed->id) {
            out.pose.resize(bones); // allocates only when the bone count changed
        }
        job.retargeter.retarget(*source, out.pose, job.undriven);
        out.job_id = handed->id;
        out.sequence = info.sequence;
        out.receive_ns = info.receive_ns;
        out.frame_index = frame_index;
        r.poses.publish();
        r.skip_marked = false;
        runs_.fetch_add(1, std::memory_order_relaxed);
    }
}

void RigTable::restart_writer() {
    // The last session's poses are not the new one's: a pose of no job goes out (this thread is
    // the writer for now), so that a rig shows none until the new session's first frame, as the
    // consumer's own path, whose new receiver has no frame, does. Rigs above the high-water mark
    // were never opened: they have no filter state and no pose.
    const int count = high_water_.load(std::memory_order_acquire);
    for (int i = 0; i < count; ++i) {
        Rig& r = rigs_[size_t(i)];
        r.filter_job = 0;
        publish_no_pose(r);
    }
}

} // namespace axis
