// The stream's frame period from receive times: the least-squares slope of receive time over the
// frame's position in the stream, so that frames read in bursts (many per network read or capture
// chunk, one receive time for all) still average out to the sender's rate. Sessions (FrameSequence
// breaks) are fitted apart and pooled: the pause between two sessions is not a frame period.
// Constant memory (running sums), for takes of any length.
#pragma once

#include <cmath>
#include <cstdint>

namespace axis {

// The frame period assumed when the receive times give none (all frames in one read or chunk).
constexpr double kFallbackFramePeriod = 1.0 / 60;

class StreamPeriodFit {
  public:
    // Frame at `position` (its place in the session: 0, 1, 2 ... counting missing frames) received
    // at `time_s`. Non-finite times are ignored.
    void add(double position, double time_s) {
        if (!std::isfinite(time_s) || !std::isfinite(position)) {
            return;
        }
        // Welford's update of the session's means and co-moments.
        ++n_;
        const double dx = position - mean_x_;
        mean_x_ += dx / double(n_);
        mean_y_ += (time_s - mean_y_) / double(n_);
        sxx_ += dx * (position - mean_x_);
        sxy_ += dx * (time_s - mean_y_);
    }
    // The next add() starts a new session.
    void new_session() {
        pooled_xx_ += sxx_;
        pooled_xy_ += sxy_;
        n_ = 0;
        mean_x_ = mean_y_ = sxx_ = sxy_ = 0;
    }
    // Seconds per frame; 0 when the times give none (fewer than two distinct ones).
    double period() const {
        const double xx = pooled_xx_ + sxx_, xy = pooled_xy_ + sxy_;
        return xx > 0 && xy > 0 ? xy / xx : 0;
    }

  private:
    uint64_t n_ = 0;
    double mean_x_ = 0, mean_y_ = 0, sxx_ = 0, sxy_ = 0, pooled_xx_ = 0, pooled_xy_ = 0;
};

} // namespace axis
