// Resamples the mocap stream at render time, so that 60 Hz mocap looks smooth at 144 Hz.
//
// Added latency: exactly `delay_s` (the pose shown at render time t is the stream's pose at
// t - delay_s, interpolated between the two frames around it). Choose delay_s a little above one
// frame interval plus the network jitter (e.g. 0.025 s for 60 Hz); with a smaller delay the newest
// frame is often not yet there and the buffer holds the newest pose instead (no extrapolation).
#pragma once

#include "source_pose.h"

#include <array>

namespace axis {

class InterpolationBuffer {
  public:
    static constexpr int kCapacity = 32;
    // The longest delay, the one home of that bound: kCapacity frames of a 60 Hz stream (0.53 s).
    // A longer one would show the oldest frame held instead of the pose that long ago.
    static constexpr double kMaxDelaySeconds = 0.5;

    // Clamped to 0..kMaxDelaySeconds.
    void set_delay(double delay_s) {
        delay_ = delay_s < 0 ? 0 : delay_s > kMaxDelaySeconds ? kMaxDelaySeconds : delay_s;
    }
    double delay() const { return delay_; }
    void clear() { count_ = 0; }
    int size() const { return count_; }

    // A received pose with its arrival (or stream) time, seconds; times must not go backwards
    // (an older time clears the buffer, e.g. after a stream restart).
    void push(double time_s, const SourcePose& pose);

    // The pose at render_time_s - delay: slerp of local rotations and lerp of local positions, then
    // FK. False while the buffer is empty. Never allocates.
    bool sample(const SourceSkeleton& skeleton, double render_time_s, SourcePose& out) const;

  private:
    struct Entry {
        double time;
        SourcePose pose;
    };
    std::array<Entry, kCapacity> entries_;
    int head_ = 0; // index of the oldest
    int count_ = 0;
    double delay_ = 0.025;
};

} // namespace axis
