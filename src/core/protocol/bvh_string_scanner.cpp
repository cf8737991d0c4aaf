#include "bvh_string_scanner.h"

#include "bvh_frame.h"
#include "frame_kind.h"
#include "framer.h"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

namespace axis {

namespace {

// Byte classes of the grammar, one table lookup per byte.
enum : uint8_t { kDigit = 1, kValue = 2, kNumeric = 4, kName = 8, kSeparator = 16 };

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
            // nan, inf, infinity; MSVC's 1.#QNAN, 1.#SNAN, -1.#IND, 1.#INF, -nan(ind); hex 0x1.8p3.
            for (char v : {'n', 'N', 'a', 'A', 'i', 'I', 'f', 'F', 't', 'T', 'y', 'Y', '#', 'q', 'Q',
                           's', 'S', 'd', 'D', 'x', 'X', 'p', 'P', 'b', 'B', 'c', 'C', '(', ')', '_'}) {
                if (c == v) {
                    b |= kValue;
                }
            }
            if ((c > ' ' && c < 0x7F && c != '|') || (c >= 0x80 && c != 0xFF)) {
                b |= kName;
            }
            if (is_string_separator(uint8_t(c))) {
                b |= kSeparator;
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
inline bool is_separator(uint8_t c) {
    return kClasses.bits[c] & kSeparator;
}
inline bool is_name_byte(uint8_t c) {
    return kClasses.bits[c] & kName;
}

constexpr StringScanResult kNeedMore{StringScan::NeedMore, 0};

// The first byte at or after i (below limit) that is not a separator; runs of spaces, the
// padding a hostile peer would send, eight at a time.
inline size_t skip_separators(const uint8_t* p, size_t i, size_t limit) {
    constexpr uint64_t kSpaces = 0x2020202020202020ull;
    while (i + 8 <= limit) {
        uint64_t w;
        std::memcpy(&w, p + i, 8);
        if (w != kSpaces) {
            break;
        }
        i += 8;
    }
    while (i < limit && is_separator(p[i])) {
        ++i;
    }
    return i;
}

// The NaN spellings a token may carry after "1.#" (MSVC), trailing zeros removed.
bool is_msvc_special(std::string_view rest, bool& infinite) {
    while (!rest.empty() && rest.back() == '0') {
        rest.remove_suffix(1);
    }
    infinite = rest == "INF";
    return infinite || rest == "QNAN" || rest == "SNAN" || rest == "IND";
}

} // namespace

bool parse_string_value(const char* begin, const char* end, float& out) {
    const char* q = begin;
    bool negative = false;
    if (q < end && (*q == '+' || *q == '-')) {
        negative = *q == '-';
        ++q; // from_chars takes no plus, and the sign is applied below for every spelling
    }
    if (end - q >= 3 && q[0] == '1' && q[1] == '.' && q[2] == '#') {
        bool infinite = false;
        if (!is_msvc_special(std::string_view(q + 3, size_t(end - q - 3)), infinite)) {
            return false;
        }
        const float v = infinite ? HUGE_VALF : std::numeric_limits<float>::quiet_NaN();
        out = negative ? -v : v;
        return true;
    }
    const bool hex = end - q > 2 && q[0] == '0' && (q[1] == 'x' || q[1] == 'X');
    const char* digits = hex ? q + 2 : q;
    const std::chars_format format = hex ? std::chars_format::hex : std::chars_format::general;
    if (digits < end && (*digits == '+' || *digits == '-')) {
        return false; // a second sign
    }
    float v = 0;
    auto [after, ec] = std::from_chars(digits, end, v, format);
    if (ec == std::errc::result_out_of_range) {
        // Beyond float range or below its smallest denormal: go through double and saturate.
        double d = 0;
        auto wide = std::from_chars(digits, end, d, format);
        after = wide.ptr;
        ec = wide.ec;
        if (ec == std::errc::result_out_of_range) {
            bool tiny = false;
            for (const char* c = digits; c + 1 < after; ++c) {
                tiny = tiny || ((*c == 'e' || *c == 'E' || (hex && (*c == 'p' || *c == 'P'))) && c[1] == '-');
            }
            v = tiny ? 0.0f : HUGE_VALF;
            ec = std::errc();
        } else if (d > FLT_MAX) {
            v = HUGE_VALF;
        } else {
            v = float(d);
        }
    }
    if (ec != std::errc() || after != end || after == digits) {
        return false;
    }
    out = negative ? -v : v;
    return true;
}

StringScanResult scan_bvh_string(const uint8_t* p, size_t n) {
    StringScanState state;
    return scan_bvh_string(p, n, state);
}

StringScanResult scan_bvh_string(const uint8_t* p, size_t n, StringScanState& state) {
    // Every verdict depends only on bytes already seen, so a NeedMore answer can never turn into a
    // different verdict than the one the whole stream would have given.
    //
    // A rejection also says how many leading bytes cannot begin a frame. Before the name is read,
    // the candidates skipped fail the same way (the same digits before the same wrong byte, the
    // same name). After it, no string frame may start inside the rejected candidate at all (see
    // StringScanResult::poisoned), so the skip goes to the byte that decided; only names may hold
    // a byte starting a binary packet, and the skip stops before the first such byte.
    enum Stage : uint8_t { kIndex, kAfterIndex, kName, kBetween, kValue, kBar };
    const size_t limit = n < kMaxStringFrameBytes ? n : kMaxStringFrameBytes;
    StringScanState s = state;
    size_t i = s.at;
    auto reject = [&](size_t skip) {
        if (s.first_binary != 0 && skip > s.first_binary) {
            skip = s.first_binary;
        }
        return StringScanResult{StringScan::NotAFrame, skip < 1 ? 1 : skip, 0};
    };
    // A candidate whose name was read is rejected at byte `at`: nothing before it starts a frame.
    auto reject_read = [&](size_t at) {
        StringScanResult r = reject(at);
        r.poisoned = at < 1 ? 1 : at;
        return r;
    };
    while (i < limit) {
        const uint8_t c = p[i];
        switch (s.stage) {
        case kIndex:
            if (is_digit(c)) {
                if (i >= 10) {
                    // Too long an index: so is every candidate starting more than 10 digits before
                    // the end of this run of digits.
                    while (i < limit && is_digit(p[i])) {
                        ++i;
                    }
                    return reject(i - 10);
                }
                ++i;
            } else if (i > 0 && (c == ' ' || c == '\t')) {
                s.stage = kAfterIndex;
                ++i;
            } else {
                return reject(i); // every digit of this run is followed by the same wrong byte
            }
            break;
        case kAfterIndex:
            if (is_separator(c)) {
                i = skip_separators(p, i + 1, limit);
            } else {
                s.stage = kName;
                s.name_begin = uint32_t(i);
                s.numeric = true;
            }
            break;
        case kName:
            if (is_name_byte(c)) {
                if (i - s.name_begin >= kMaxStringNameBytes) {
                    return reject(s.name_begin);
                }
                s.numeric = s.numeric && is_numeric_char(c);
                if (s.first_binary == 0 && is_binary_token_start(c)) {
                    s.first_binary = uint32_t(i);
                }
                ++i;
            } else {
                float unused = 0;
                if (i == s.name_begin || s.numeric || !is_string_separator(c) ||
                    parse_string_value(reinterpret_cast<const char*>(p) + s.name_begin,
                                       reinterpret_cast<const char*>(p) + i, unused)) {
                    return reject(s.name_begin);
                }
                s.stage = kBetween;
            }
            break;
        case kBetween:
        case kValue:
            // The values: one tight loop over tokens and separators, no dispatch per byte.
            for (;;) {
                if (s.stage == kBetween) {
                    i = skip_separators(p, i, limit);
                    if (i >= limit) {
                        break;
                    }
                    const uint8_t b = p[i];
                    if (b == '|') {
                        if (s.values > kMaxBvhValues) {
                            return reject_read(i);
                        }
                        s.stage = kBar;
                        ++i;
                        break;
                    }
                    if (!is_value_char(b)) {
                        return reject_read(i); // a byte that belongs to no part of the grammar
                    }
                    s.stage = kValue;
                    s.token_begin = uint32_t(i);
                }
                // The rest of the token, up to its 32-byte limit.
                const size_t cap = s.token_begin + 32 < limit ? s.token_begin + 32 : limit;
                while (i < cap && is_value_char(p[i])) {
                    ++i;
                }
                if (i >= limit) {
                    break;
                }
                const uint8_t b = p[i];
                if (is_value_char(b) || (!is_separator(b) && b != '|')) {
                    return reject_read(i); // too long, or a byte no value has
                }
                s.stage = kBetween;
                if (s.values <= kMaxBvhValues) {
                    ++s.values; // past the limit: read on to the candidate's end, which it poisons
                }
            }
            break;
        case kBar:
            if (c != '|' || s.values == 0) {
                return reject_read(i);
            }
            return {StringScan::Frame, i + 1, 0};
        }
    }
    if (n >= kMaxStringFrameBytes) {
        // Too long for a frame: after the name, so is every candidate inside this one.
        return s.stage >= kBetween ? reject_read(limit) : reject(1);
    }
    s.at = uint32_t(i);
    state = s;
    return kNeedMore;
}

} // namespace axis
