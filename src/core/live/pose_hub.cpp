#include "pose_hub.h"

#include "core/base/frame_mailbox.h"

namespace axis {

namespace {
// A posed frame and whose it is: a recycled slot's mailbox holds the last avatar's frame until the
// new avatar's first one is published.
struct Entry {
    uint32_t avatar = 0;
    PerformerFrame frame;
};
} // namespace

struct PoseHub::Slot {
    std::atomic<int64_t> key{-1}; // the avatar whose frames the writer posts here (-1: none yet)
    mutable FrameMailbox<Entry> box;
};

PoseHub::PoseHub(const SourceSkeleton& skeleton, std::shared_ptr<RigTable> rigs)
    : skeleton_(skeleton), rigs_(std::move(rigs)) {}

PoseHub::~PoseHub() = default;

void PoseHub::begin_session(int slots) {
    // A reader on another thread must not see the slots being replaced.
    std::lock_guard<std::mutex> lock(reader_mutex_);
    slot_count_ = slots > 0 ? slots : 0;
    // New mailboxes: none holds a pose of the last session, whose sequences the new one repeats.
    slots_.reset(slot_count_ > 0 ? new Slot[size_t(slot_count_)] : nullptr);
    if (rigs_) {
        rigs_->restart_writer(); // no writer runs now
    }
}

void PoseHub::on_bvh_frame(int slot, const BvhFrame& frame, const FrameInfo& info) {
    if (slot < 0 || slot >= slot_count_) {
        return;
    }
    Slot& s = slots_[size_t(slot)];
    if (s.key.load(std::memory_order_relaxed) != int64_t(info.avatar_index)) {
        s.key.store(int64_t(info.avatar_index), std::memory_order_release);
    }
    Entry& e = s.box.write_buffer();
    e.avatar = info.avatar_index;
    // Here, once per frame: Euler -> quaternion and FK (a few µs) leave the consumers' thread
    // (Godot's main thread) whatever the number of consumers.
    pose_frame(skeleton_, frame, info, e.frame);
    if (rigs_) {
        // From the pose just made, before it is published: a rig's pose and the feed's are the
        // same frame's.
        rigs_->run(info, e.frame.frame_index, skeleton_, e.frame.pose);
    }
    s.box.publish();
    poses_.fetch_add(1, std::memory_order_relaxed);
}

LatestPose PoseHub::latest(uint32_t avatar, uint64_t known_sequence, PerformerFrame& out) const {
    std::lock_guard<std::mutex> lock(reader_mutex_);
    for (int i = 0; i < slot_count_; ++i) {
        const Slot& s = slots_[size_t(i)];
        if (s.key.load(std::memory_order_acquire) != int64_t(avatar)) {
            continue;
        }
        const Entry* e = s.box.read();
        if (e == nullptr || e->avatar != avatar) {
            return LatestPose::None; // the slot's new avatar has published nothing yet
        }
        if (e->frame.sequence == known_sequence) {
            return LatestPose::Unchanged;
        }
        out = e->frame;
        return LatestPose::Fresh;
    }
    return LatestPose::None;
}

} // namespace axis
