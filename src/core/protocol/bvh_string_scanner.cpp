#include "bvh_string_scanner.h"

#include "bvh_frame.h"
#include "frame_kind.h"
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
static_assert(StringTail::kTokens > uint32_t(kMaxBvhValues), "a full ring proves a count over the limit");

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

// Tokens of the tail that start at or after `e`: the values a candidate whose name ends at `e`
// has already seen. Names end further on with each candidate, so the cursor only moves forward.
// When starts were dropped and `e` precedes the oldest kept one, the answer is kTokens, which is
// over the limit just as the true count is.
uint32_t values_from(StringTail& t, uint64_t e) {
    const uint64_t oldest = t.pushed > StringTail::kTokens ? t.pushed - StringTail::kTokens : 0;
    if (t.cursor < oldest) {
        t.cursor = oldest;
    }
    while (t.cursor < t.pushed && t.starts[t.cursor % StringTail::kTokens] < e) {
        ++t.cursor;
    }
    return uint32_t(t.pushed - t.cursor);
}

void push_token(StringTail& t, uint64_t start) {
    t.starts[t.pushed % StringTail::kTokens] = start;
    ++t.pushed;
}

} // namespace

StringScanResult scan_bvh_string(const uint8_t* p, size_t n) {
    StringScanState state;
    return scan_bvh_string(p, n, state);
}

StringScanResult scan_bvh_string(const uint8_t* p, size_t n, StringScanState& state, StringTail* tail,
                                 uint64_t pos) {
    // Every verdict depends only on bytes already seen, so a NeedMore answer can never turn into a
    // different verdict than the one the whole stream would have given.
    //
    // A rejection also says how many leading bytes cannot begin a frame. The argument: a later
    // candidate whose values reach the byte that failed this one fails there too (same byte, same
    // stage, a count no higher), so only candidates whose index or name covers that byte remain,
    // i.e. those from the token before the failing one. Names are the only part that may hold a
    // byte starting a binary packet; the skip stops before the first such byte.
    enum Stage : uint8_t { kIndex, kAfterIndex, kName, kBetween, kValue, kBar };
    const size_t limit = n < kMaxStringFrameBytes ? n : kMaxStringFrameBytes;
    StringScanState s = state;
    size_t i = s.at;
    auto save_tail = [&] {
        if (tail && s.extends_tail && (s.stage == kBetween || s.stage == kValue)) {
            tail->end = pos + i;
            tail->stage = s.stage;
            tail->token_begin = pos + s.token_begin;
        }
    };
    auto reject = [&](size_t skip) {
        save_tail();
        if (s.first_binary != 0 && skip > s.first_binary) {
            skip = s.first_binary;
        }
        return StringScanResult{StringScan::NotAFrame, skip < 1 ? 1 : skip};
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
                    return reject(s.name_begin);
                }
                s.numeric = s.numeric && is_numeric_char(c);
                if (s.first_binary == 0 && is_binary_token_start(c)) {
                    s.first_binary = uint32_t(i);
                }
                ++i;
            } else if (i == s.name_begin || s.numeric || !is_string_separator(c)) {
                return reject(s.name_begin);
            } else {
                s.stage = kBetween;
                s.last_token_begin = s.name_begin;
                if (tail) {
                    const uint64_t e = pos + i;
                    s.extends_tail = true;
                    if (tail->valid && tail->begin <= e && e < tail->end) {
                        // The rest up to tail->end was checked for an earlier candidate.
                        const uint32_t seen = values_from(*tail, e);
                        if (seen > uint32_t(kMaxBvhValues)) {
                            s.extends_tail = false;
                            return reject(1);
                        }
                        s.values = uint16_t(seen);
                        if (seen > 0) {
                            s.last_token_begin =
                                uint32_t(tail->starts[(tail->pushed - 1) % StringTail::kTokens] - pos);
                        }
                        s.stage = tail->stage;
                        s.token_begin = uint32_t(tail->token_begin - pos);
                        i = size_t(tail->end - pos);
                    } else {
                        tail->valid = true;
                        tail->begin = tail->end = e;
                        tail->stage = kBetween;
                        tail->pushed = tail->cursor = 0;
                    }
                }
            }
            break;
        case kBetween:
            if (is_string_separator(c)) {
                ++i;
            } else if (c == '|') {
                save_tail(); // the bar ends the run other candidates may share
                s.extends_tail = false;
                s.stage = kBar;
                ++i;
            } else if (is_value_char(c)) {
                s.stage = kValue;
                s.token_begin = uint32_t(i);
            } else {
                return reject(s.last_token_begin); // a byte that belongs to no part of the grammar
            }
            break;
        case kValue:
            if (is_value_char(c)) {
                if (i - s.token_begin >= 32) {
                    return reject(s.last_token_begin);
                }
                ++i;
            } else if (!is_string_separator(c) && c != '|') {
                return reject(s.last_token_begin);
            } else {
                if (tail && s.extends_tail) {
                    push_token(*tail, pos + s.token_begin);
                }
                s.last_token_begin = s.token_begin;
                s.stage = kBetween;
                if (++s.values > kMaxBvhValues) {
                    // Later candidates have fewer values here: they may still be frames.
                    return reject(1);
                }
            }
            break;
        case kBar:
            if (c != '|' || s.values == 0) {
                return reject(s.last_token_begin);
            }
            return {StringScan::Frame, i + 1};
        }
    }
    if (n >= kMaxStringFrameBytes) {
        return reject(1); // later candidates have room left
    }
    save_tail();
    s.at = uint32_t(i);
    state = s;
    return kNeedMore;
}

} // namespace axis
