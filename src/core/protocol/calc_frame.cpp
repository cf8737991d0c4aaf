#include "calc_frame.h"

namespace axis {

int calc_block_size(uint32_t category, uint32_t mask) {
    if (category == 1) {
        static constexpr int kBytes[8] = {4, 16, 12, 12, 12, 12, 16, 4};
        int size = 0;
        for (int bit = 0; bit < 8; ++bit) {
            if (mask & (1u << bit)) {
                size += kBytes[bit];
            }
        }
        return size;
    }
    if (category == 2) {
        // "PNL" layout (docs/protocol.md §4.2): framed and sized, fields not decoded.
        static constexpr int kBytes[8] = {4, 4, 4, 16, 12, 12, 12, 4};
        int size = 0;
        for (int bit = 0; bit < 8; ++bit) {
            if (mask & (1u << bit)) {
                size += kBytes[bit];
            }
        }
        if (mask & 0x300) {
            size += 4;
        }
        return size;
    }
    return 0;
}

} // namespace axis
