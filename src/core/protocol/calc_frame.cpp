#include "calc_frame.h"

#include "calc_fields.h"

namespace axis {

int calc_block_size(uint32_t category, uint32_t mask) {
    if (category == 1) {
        return calc_fields_bytes(kCalcFields, mask);
    }
    if (category == 2) {
        // "PNL" layout (docs/protocol.md §4.2): framed and sized, fields not decoded.
        static constexpr int kBytes[8] = {4, 4, 4, 16, 12, 12, 12, 4};
        int size = (mask & 0x300) ? 4 : 0;
        for (int bit = 0; bit < 8; ++bit) {
            size += (mask & (1u << bit)) ? kBytes[bit] : 0;
        }
        return size;
    }
    return 0;
}

} // namespace axis
