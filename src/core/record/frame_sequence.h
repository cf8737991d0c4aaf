// The one ordering rule of recorded frames (BVH export in the CLI and in the recorder, and the
// recorder's takes): stream frames are taken by their frame_index within a session, never by
// their receive time (the frames of one network read, or of one capture chunk, share it).
//
//   next index = last + 1                 the next frame
//   last + 2 .. last + kMaxFilledFrames+1 a gap in the session: the missing frames may be filled
//   the same index                        a repeated frame: skipped (and counted)
//   further ahead, or back                a break: a new session (Axis Studio restarted, the
//                                         counter was reset) or a jump no fill should bridge
//
// The u32 counter wraps: 0xFFFFFFFF -> 0 is the next frame. String frames carry no frame_index:
// their callers number them 0, 1, 2... per avatar, so they never gap.
#pragma once

#include <cstdint>

namespace axis {

// The longest gap a session may have and stay one session: the missing frames of a longer one
// would not be a network hiccup but a stall or a corrupt header, and filling them could write
// gigabytes (1024 frames: 4.3 s at 240 Hz, 17 s at 60 Hz, about 3.6 MB of BVH rows).
constexpr uint32_t kMaxFilledFrames = 1024;

enum class FrameStep : uint8_t {
    First,  // the first frame
    Next,   // the frame after the last (missing() frames in between, at most kMaxFilledFrames)
    Repeat, // the same frame_index as the last: skip it
    Break,  // a new session starts with this frame
};

class FrameSequence {
  public:
    // Classifies `frame_index` and, unless it is a Repeat, makes it the last one.
    FrameStep step(uint32_t frame_index) {
        if (!started_) {
            started_ = true;
            last_ = frame_index;
            missing_ = 0;
            return FrameStep::First;
        }
        const uint32_t delta = frame_index - last_; // unsigned: a wrap of the counter is a step of 1
        if (delta == 0) {
            missing_ = 0;
            return FrameStep::Repeat;
        }
        previous_ = last_;
        last_ = frame_index;
        if (delta - 1 <= kMaxFilledFrames) {
            missing_ = delta - 1;
            return FrameStep::Next;
        }
        missing_ = 0;
        return FrameStep::Break;
    }
    // Frames missing before the frame of the last Next.
    uint32_t missing() const { return missing_; }
    // The frame_index before the last Next or Break.
    uint32_t previous() const { return previous_; }
    uint32_t last() const { return last_; }
    bool started() const { return started_; }

  private:
    uint32_t last_ = 0, previous_ = 0, missing_ = 0;
    bool started_ = false;
};

} // namespace axis
