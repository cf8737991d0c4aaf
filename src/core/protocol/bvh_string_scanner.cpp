#include "bvh_string_scanner.h"

#include "bvh_frame.h"
#include "framer.h"

namespace axis {

namespace {

// Byte classes of the grammar, one table lookup per byte.
enum : uint8_t { kDigit = 1, kValue = 2, kNumeric = 4, kName = 8 };

struct ClassTable {
    uint8_t bits[256] = {};
    constexpr ClassTable() {
        for (int c = 0; c < 256; ++c) {
            uint8_t b = 0;
            if (c >= '0' && c <= '9') {
                b |= kDigit | kValue | kNumeric;
            }
            for (char v : {'+', '-', '.', 'e', 'E'}) {
                if (c == v) {
                    b |= kValue | kNumeric;
                }
            }
            for (char v : {'n', 'N', 'a', 'A', 'i', 'I', 'f', 'F'}) {
                if (c == v) {
                    b |= kValue;
                }
            }
            if ((c > ' ' && c < 0x7F && c != '|') || (c >= 0x80 && c != 0xFF)) {
                b |= kName;
            }
            bits[c] = b;
        }
    }
};

constexpr ClassTable kClasses;

inline bool is_digit(uint8_t c) {
    return kClasses.bits[c] & kDigit;
}
inline bool is_value_char(uint8_t c) {
    return kClasses.bits[c] & kValue;
}
inline bool is_numeric_char(uint8_t c) {
    return kClasses.bits[c] & kNumeric;
}
inline bool is_name_byte(uint8_t c) {
    return kClasses.bits[c] & kName;
}

constexpr StringScanResult kNeedMore{StringScan::NeedMore, 0};
constexpr StringScanResult kNot{StringScan::NotAFrame, 0};

} // namespace

StringScanResult scan_bvh_string(const uint8_t* p, size_t n) {
    StringScanState state;
    return scan_bvh_string(p, n, state);
}

StringScanResult scan_bvh_string(const uint8_t* p, size_t n, StringScanState& state) {
    // Every verdict depends only on bytes already seen, so a NeedMore answer can never turn into a
    // different verdict than the one the whole stream would have given.
    enum Stage : uint8_t { kIndex, kAfterIndex, kName, kBetween, kValue, kBar };
    const size_t limit = n < kMaxStringFrameBytes ? n : kMaxStringFrameBytes;
    StringScanState s = state;
    size_t i = s.at;
    while (i < limit) {
        const uint8_t c = p[i];
        switch (s.stage) {
        case kIndex:
            if (is_digit(c)) {
                if (i >= 10) {
                    return kNot;
                }
                ++i;
            } else if (i > 0 && (c == ' ' || c == '\t')) {
                s.stage = kAfterIndex;
                ++i;
            } else {
                return kNot;
            }
            break;
        case kAfterIndex:
            if (is_string_separator(c)) {
                ++i;
            } else {
                s.stage = kName;
                s.name_begin = uint32_t(i);
                s.numeric = true;
            }
            break;
        case kName:
            if (is_name_byte(c)) {
                if (i - s.name_begin >= kMaxStringNameBytes) {
                    return kNot;
                }
                s.numeric = s.numeric && is_numeric_char(c);
                ++i;
            } else if (i == s.name_begin || s.numeric || !is_string_separator(c)) {
                return kNot;
            } else {
                s.stage = kBetween;
            }
            break;
        case kBetween:
            if (is_string_separator(c)) {
                ++i;
            } else if (c == '|') {
                s.stage = kBar;
                ++i;
            } else if (is_value_char(c)) {
                s.stage = kValue;
                s.token_begin = uint32_t(i);
            } else {
                return kNot; // a byte that belongs to no part of the grammar
            }
            break;
        case kValue:
            if (is_value_char(c)) {
                if (i - s.token_begin >= 32) {
                    return kNot;
                }
                ++i;
            } else if ((!is_string_separator(c) && c != '|') || ++s.values > kMaxBvhValues) {
                return kNot;
            } else {
                s.stage = kBetween;
            }
            break;
        case kBar:
            if (c != '|' || s.values == 0) {
                return kNot;
            }
            return {StringScan::Frame, i + 1};
        }
    }
    if (n >= kMaxStringFrameBytes) {
        return kNot;
    }
    s.at = uint32_t(i);
    state = s;
    return kNeedMore;
}

} // namespace axis
