#include "bvh_string_scanner.h"

#include "bvh_frame.h"
#include "frame_kind.h"
#include "framer.h"

#include <cstring>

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
            for (char v : {'n', 'N', 'a', 'A', 'i', 'I', 'f', 'F'}) {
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
    // This candidate has K = s.values > kMaxBvhValues values t1..tK after its name t0. A later
    // candidate whose name is tj has K - j of them, so it too fails by count once token
    // kMaxBvhValues + 1 + j completes: every candidate whose index lies before token
    // K - kMaxBvhValues - 1 is dead, all found in one pass over the run instead of one rescan each.
    auto past_limit_skip = [&]() -> size_t {
        const uint32_t dead =
            uint32_t(s.values) - uint32_t(kMaxBvhValues) - 1; // index of the first live index token
        if (dead == 0) {
            return s.name_begin;
        }
        return size_t(tail->starts[(tail->pushed - (uint32_t(kMaxBvhValues) + 2)) % StringTail::kTokens] -
                      pos);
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
                // Up to ten candidates (the digits of one index) cross the same separators: a
                // long run is crossed once and remembered.
                if (tail && pos + i >= tail->separators_begin && pos + i < tail->separators_end) {
                    i = size_t(tail->separators_end - pos);
                    i = i < limit ? i : limit;
                    break;
                }
                const size_t from = i;
                i = skip_separators(p, i + 1, limit);
                if (tail) {
                    tail->separators_begin = pos + from;
                    tail->separators_end = pos + i;
                }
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
                        save_tail(); // the bar ends the run other candidates may share
                        if (s.values > kMaxBvhValues) {
                            return reject(past_limit_skip());
                        }
                        s.extends_tail = false;
                        s.stage = kBar;
                        ++i;
                        break;
                    }
                    if (!is_value_char(b)) {
                        return reject(s.last_token_begin); // a byte that belongs to no part of the grammar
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
                    return reject(s.last_token_begin); // too long, or a byte no value has
                }
                if (tail && s.extends_tail) {
                    push_token(*tail, pos + s.token_begin);
                }
                s.last_token_begin = s.token_begin;
                s.stage = kBetween;
                if (++s.values > kMaxBvhValues && !tail) {
                    return reject(1); // later candidates have fewer values here: they may be frames
                }
                // With a tail, a candidate over the limit reads on (see past_limit_skip).
            }
            break;
        case kBar:
            if (c != '|' || s.values == 0) {
                return reject(s.last_token_begin);
            }
            return {StringScan::Frame, i + 1};
        }
    }
    if (s.values > kMaxBvhValues) {
        return reject(past_limit_skip());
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
