#include "rig_driver.h"

#include <algorithm>

namespace axis {

namespace {

// Copies the parts `reads` names per bone (Retargeter::given_reads()) from `from` into `to`; true
// when any of them differed.
bool assign_given_reads(const std::vector<uint8_t>& reads, const TargetPose& from, TargetPose& to) {
    const size_t count = std::min({reads.size(), from.local.size(), to.local.size()});
    bool changed = false;
    for (size_t i = 0; i < count; ++i) {
        const BoneTransform& now = from.local[i];
        BoneTransform& seen = to.local[i];
        if (reads[i] & Retargeter::kGivenRotation) {
            changed |= now.rotation != seen.rotation;
            seen.rotation = now.rotation;
        }
        if (reads[i] & Retargeter::kGivenPositionScale) {
            changed |= now.position != seen.position || now.scale != seen.scale;
            seen.position = now.position;
            seen.scale = now.scale;
        }
    }
    return changed;
}

} // namespace

void RigDriver::configure(int bone_count, const OneEuroParams& filter, bool filter_enabled, double delay_s) {
    filter_ = filter;
    stream_.configure(filter, filter_enabled, delay_s);
    given_.resize(bone_count);
    output_.resize(bone_count);
    setup_changed();
}

void RigDriver::setup_changed() {
    output_valid_ = false;
    drop_job(); // the job holds a copy of the old retargeter
}

void RigDriver::drop_job() {
    stable_passes_ = 0;
    if (job_id_ == 0) {
        return; // none handed, or already stopped
    }
    job_id_ = 0;
    // Stop the receive thread's work for it (once, not every pass the job stays dropped).
    if (const std::shared_ptr<RigTable> table = owner_.lock()) {
        table->set_job(slot_, nullptr, 0);
    }
}

void RigDriver::release() {
    drop_job();
    give_back_rig();
}

void RigDriver::give_back_rig() {
    if (const std::shared_ptr<RigTable> table = slot_ >= 0 ? owner_.lock() : nullptr) {
        table->close(slot_);
    }
    slot_ = -1;
    owner_.reset();
}

bool RigDriver::owned_by(const std::shared_ptr<RigTable>& table) const {
    return !owner_.owner_before(table) && !table.owner_before(owner_);
}

RigDriver::Drive RigDriver::drive(const DriveInput& in) {
    if (in.avatar != avatar_) {
        // Another performer: its frames are not the stream's, nor is the job's avatar.
        avatar_ = in.avatar;
        stream_.reset();
        output_valid_ = false;
        drop_job();
    }
    // Read once for both routes: a part that moved since the last pass makes the job stale (it was
    // handed a copy) and the last result too.
    const bool reads_given = in.given != nullptr;
    const bool given_moved =
        reads_given && assign_given_reads(in.retargeter->given_reads(), *in.given, given_);
    if (const TargetPose* pose = from_receive_thread(in, given_moved)) {
        return {Route::ReceiveThread, pose};
    }
    return on_caller_thread(in, reads_given, given_moved);
}

const TargetPose* RigDriver::from_receive_thread(const DriveInput& in, bool given_moved) {
    if (!in.receive_thread || stream_.delay() > 0 || in.avatar < 0 || in.avatar > int64_t(UINT32_MAX)) {
        drop_job(); // resampling at render time is the caller's work
        return nullptr;
    }
    if (given_moved) {
        drop_job(); // the rig parts the job was made with moved (an animation, a script)
        return nullptr;
    }
    const std::shared_ptr<RigTable>& table = in.source->rig_table();
    if (job_id_ != 0 && !owned_by(table)) {
        drop_job(); // another receiver: its table has never heard of this job
    }
    if (stable_passes_ < kRigStableFrames) {
        ++stable_passes_;
        return nullptr;
    }
    if (job_id_ == 0 && !hand_job(in, table)) {
        return nullptr;
    }
    const RigPose* pose = table->latest(slot_, in.now_ns);
    return pose != nullptr ? &pose->pose : nullptr; // null: no frame retargeted by this job yet
}

bool RigDriver::hand_job(const DriveInput& in, const std::shared_ptr<RigTable>& table) {
    if (slot_ >= 0 && !owned_by(table)) {
        give_back_rig(); // its job was dropped already; the passes held still stay counted
    }
    if (slot_ < 0) {
        slot_ = table->open();
        if (slot_ < 0) {
            return false; // every rig of the table is taken: the caller's route does the work
        }
        owner_ = table;
    }
    auto job = std::make_shared<RigJob>();
    job->avatar = uint32_t(in.avatar);
    job->retargeter = *in.retargeter;
    job->undriven = in.undriven;
    job->filter_enabled = stream_.filter_enabled();
    job->filter = filter_;
    if (in.given != nullptr) {
        job->given = given_;
    }
    job_id_ = table->set_job(slot_, std::move(job), in.now_ns);
    ++jobs_handed_;
    return job_id_ != 0;
}

RigDriver::Drive RigDriver::on_caller_thread(const DriveInput& in, bool reads_given, bool given_moved) {
    const PerformerFrame* frame = in.source->latest_frame(in.avatar);
    if (frame == nullptr) {
        return {};
    }
    const bool fresh = stream_.offer(*in.skeleton, frame->sequence, frame->receive_s(), frame->pose);
    // Without a delay the shown pose only changes with a new frame, so when neither it nor the
    // given rig parts changed, the last result stands.
    if (fresh || given_moved || stream_.delay() > 0 || !output_valid_) {
        if (reads_given) {
            // The retarget places the driven bones under the rig's live parts, as the job does.
            assign_given_reads(in.retargeter->given_reads(), given_, output_);
        }
        double shown_time = 0.0;
        const SourcePose& shown = stream_.sample(*in.skeleton, double(in.now_ns) * 1e-9, shown_time);
        in.retargeter->retarget(shown, output_, in.undriven);
        output_valid_ = true;
    }
    return {Route::CallerThread, &output_};
}

} // namespace axis
