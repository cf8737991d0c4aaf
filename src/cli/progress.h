// Progress lines on stderr for long runs (record, replay, csv), every few seconds.
#pragma once

#include "args.h"

#include <chrono>

namespace axis::cli {

class Progress {
  public:
    explicit Progress(double interval_s) : interval_s_(interval_s), next_(clock::now() + span()) {}
    // True once per interval (never when the interval is 0); the caller then prints its line.
    bool due() {
        if (interval_s_ <= 0 || clock::now() < next_) {
            return false;
        }
        next_ = clock::now() + span();
        return true;
    }
    double elapsed_s() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

  private:
    using clock = std::chrono::steady_clock;
    clock::duration span() const {
        return std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(interval_s_));
    }
    double interval_s_;
    clock::time_point start_ = clock::now(), next_;
};

// --progress S: seconds between progress lines on stderr (default 5; 0: none).
inline void add_progress_option(ArgParser& args, double& seconds) {
    args.number("--progress", "S", "a progress line on stderr every S seconds (default 5; 0: none)", 0, 1e6,
                seconds);
}

} // namespace axis::cli
