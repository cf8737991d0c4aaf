// Where and when a frame was received; returned next to every frame the receiver hands out.
#pragma once

#include "core/base/clock.h" // receive_ns is on this clock
#include "core/protocol/frame_kind.h"

#include <cstdint>

namespace axis {

struct FrameInfo {
    FrameKind kind = FrameKind::Bvh;
    uint32_t avatar_index = 0;
    int64_t receive_ns = 0; // steady clock (monotonic_ns()) when its last byte was read
    uint64_t sequence = 0;  // 1, 2, 3, ... per avatar, counting every frame the receiver took in
};

} // namespace axis
