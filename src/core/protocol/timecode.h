// SMTPE-like timecode packed into u32@54 of a BVH header (docs/protocol.md §2.6).
#pragma once

#include <cstdint>
#include <optional>

namespace axis {

struct Timecode {
    uint8_t hour = 0, minute = 0, second = 0;
    uint16_t frame = 0;
    uint8_t rate_code = 0;

    // 0 means "no timecode".
    static std::optional<Timecode> unpack(uint32_t value);
    uint32_t pack() const;
};

} // namespace axis
