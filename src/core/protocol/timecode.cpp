#include "timecode.h"

namespace axis {

std::optional<Timecode> Timecode::unpack(uint32_t v) {
    if (v == 0) {
        return std::nullopt;
    }
    Timecode t;
    t.frame = uint16_t(v & 0x3FF);
    t.second = uint8_t((v >> 10) & 0x3F);
    t.minute = uint8_t((v >> 16) & 0x3F);
    t.hour = uint8_t((v >> 22) & 0x1F);
    t.rate_code = uint8_t((v >> 27) & 0x1F);
    return t;
}

uint32_t Timecode::pack() const {
    return uint32_t(frame & 0x3FF) | uint32_t(second & 0x3F) << 10 | uint32_t(minute & 0x3F) << 16 |
           uint32_t(hour & 0x1F) << 22 | uint32_t(rate_code & 0x1F) << 27;
}

} // namespace axis
