// The newest source pose of a live stream turned into the pose to show now: optional One-Euro
// filtering of each new frame, and optional resampling at render time through an
// InterpolationBuffer (which adds exactly `delay_s` of latency).
//
//   stream.configure(filter_params, filter_enabled, delay_s);
//   each render frame: stream.offer(source, info.sequence, arrival_s, newest_pose);
//                      const SourcePose& shown = stream.sample(source, now_s, shown_time_s);
//
// Frames are told apart by their sequence number, so a render rate above the stream rate neither
// speeds up the filter nor puts duplicate entries into the buffer. No allocation.
#pragma once

#include "interpolation_buffer.h"
#include "one_euro_filter.h"
#include "source_pose.h"

#include <cstdint>

namespace axis {

class PoseStream {
  public:
    // Forgets every frame seen so far.
    void configure(const OneEuroParams& filter_params, bool filter_enabled, double delay_s);
    void reset();

    // Offers the newest frame; returns true when it had not been offered before.
    bool offer(const SourceSkeleton& source, uint64_t sequence, double time_s, const SourcePose& pose);

    // The pose to show at `now_s` (steady-clock seconds) and the stream moment it shows. Before
    // the first offer() it is the pose passed to nothing: check has_frame().
    const SourcePose& sample(const SourceSkeleton& source, double now_s, double& shown_time_s);

    bool has_frame() const { return has_frame_; }
    bool filter_enabled() const { return filter_enabled_; }
    double delay() const { return delay_; }

  private:
    PoseFilter filter_;
    InterpolationBuffer buffer_;
    bool filter_enabled_ = false;
    double delay_ = 0;
    bool has_frame_ = false;
    uint64_t last_sequence_ = 0;
    double frame_time_ = 0;
    SourcePose frame_;   // newest frame, filtered when enabled
    SourcePose sampled_; // resampled at render time when a delay is set
};

} // namespace axis
