#include "calc_taps.h"

namespace axis {

void CalcTaps::offer(const AnyFrame& frame, const FrameInfo& info) {
    if (frame.kind != FrameKind::Calc && frame.kind != FrameKind::CalcLegacy) {
        return;
    }
    const uint32_t avatar = frame.avatar_index();
    taps_.push(avatar, [&](CalcTapFrame& slot) {
        ++queued_;
        slot.info = info;
        slot.info.kind = frame.kind;
        slot.info.avatar_index = avatar;
        // Assigning the alternative in place: a fixed-size copy, no allocation.
        if (frame.kind == FrameKind::Calc) {
            slot.frame = frame.calc;
        } else {
            slot.frame = frame.legacy;
        }
    });
}

} // namespace axis
