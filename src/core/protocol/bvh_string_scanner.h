// Recognises a BVH string frame "<index> <name> v0 ... vN ||" at the start of a byte range. Shared
// by the framer (to find frames) and the decoder (to parse them), so both agree on the grammar.
#pragma once

#include <cstddef>
#include <cstdint>

namespace axis {

enum class StringScan { Frame, NeedMore, NotAFrame };

struct StringScanResult {
    StringScan status;
    // Frame: bytes up to and including "||". NotAFrame: how many bytes (>= 1) at the start are
    // proven unable to begin a frame of any kind, so a caller may drop them without looking.
    size_t size;
    // NotAFrame after the name was read: the rejected candidate reaches this far (the byte that
    // decided it). No string frame may start before it: a frame that starts inside a rejected
    // one is its tail read as a new frame (a value taken for an index, the next for a name).
    // The skip in `size` may stop short of it, before a byte that may start a binary packet.
    size_t poisoned = 0;
};

// Separators inside a string frame: space, tab, and NUL (one emulator sends a NUL after each
// literal it writes).
constexpr bool is_string_separator(uint8_t c) {
    return c == ' ' || c == '\t' || c == 0;
}

// Grammar, strict enough that binary data is rejected within a few bytes:
//   index = 1..10 ASCII digits; then separators;
//   name = 1..kMaxStringNameBytes bytes of printable ASCII or UTF-8 (>= 0x80), not '|', not
//          purely numeric and not a value (so that a stream joined mid-frame does not take a
//          value, "nan" included, for a name);
//   values = 1..kMaxBvhValues tokens of the characters numbers are written with on any platform
//          (digits, + - . e E, the letters of nan/inf/infinity, MSVC's "1.#QNAN", "-1.#IND",
//          "-nan(ind)", and hexadecimal floats "0x1p3"), each at most 32 bytes;
//   then "||". The whole frame is at most kMaxStringFrameBytes.
StringScanResult scan_bvh_string(const uint8_t* p, size_t n);

// One value token as the decoder reads it: decimal and hexadecimal floats (out of float range
// saturated to +-infinity, below it 0), and every platform's spelling of NaN and infinity
// (glibc/C99 "nan", "-nan", "nan(...)", "inf", "infinity"; MSVC "1.#QNAN", "1.#SNAN", "-1.#IND",
// "1.#INF", with or without trailing zeros). False when the whole token is not a number.
bool parse_string_value(const char* begin, const char* end, float& out);

// Where a scan that answered NeedMore stopped, so the next scan of the same candidate (with more
// bytes) resumes there instead of starting over: linear time however the bytes trickle in.
struct StringScanState {
    uint32_t at = 0; // bytes already accepted; 0 = start afresh
    uint32_t token_begin = 0;
    uint32_t name_begin = 0;
    uint32_t first_binary = 0; // first byte of the name that may start a binary packet (0: none)
    uint16_t values = 0;
    uint8_t stage = 0;
    bool numeric = true;
};

// As above; `state` must be fresh ({}) for a new candidate and is updated on NeedMore.
StringScanResult scan_bvh_string(const uint8_t* p, size_t n, StringScanState& state);

} // namespace axis
