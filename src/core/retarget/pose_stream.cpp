#include "pose_stream.h"

namespace axis {

void PoseStream::configure(const OneEuroParams& filter_params, bool filter_enabled, double delay_s) {
    filter_.configure(filter_params);
    filter_enabled_ = filter_enabled;
    delay_ = delay_s > 0 ? delay_s : 0;
    buffer_.set_delay(delay_);
    reset();
}

void PoseStream::reset() {
    filter_.reset();
    buffer_.clear();
    has_frame_ = false;
    last_sequence_ = 0;
}

bool PoseStream::offer(const SourceSkeleton& source, uint64_t sequence, double time_s,
                       const SourcePose& pose) {
    if (has_frame_ && sequence == last_sequence_) {
        return false;
    }
    has_frame_ = true;
    last_sequence_ = sequence;
    frame_time_ = time_s;
    frame_ = pose;
    if (filter_enabled_) {
        filter_.apply(source, frame_, time_s);
    }
    if (delay_ > 0) {
        buffer_.push(time_s, frame_);
    }
    return true;
}

const SourcePose& PoseStream::sample(const SourceSkeleton& source, double now_s, double& shown_time_s) {
    if (delay_ > 0 && buffer_.sample(source, now_s, sampled_)) {
        shown_time_s = now_s - delay_;
        return sampled_;
    }
    shown_time_s = frame_time_;
    return frame_;
}

} // namespace axis
