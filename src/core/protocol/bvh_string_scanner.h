// Recognises a BVH string frame "<index> <name> v0 ... vN ||" at the start of a byte range. Shared
// by the framer (to find frames) and the decoder (to parse them), so both agree on the grammar.
#pragma once

#include <cstddef>
#include <cstdint>

namespace axis {

enum class StringScan { Frame, NeedMore, NotAFrame };

struct StringScanResult {
    StringScan status;
    size_t size; // Frame: bytes up to and including "||"
};

// Separators inside a string frame: space, tab, and NUL (one emulator sends a NUL after each
// literal it writes).
inline bool is_string_separator(uint8_t c) {
    return c == ' ' || c == '\t' || c == 0;
}

// Grammar, strict enough that binary data is rejected within a few bytes:
//   index = 1..10 ASCII digits; then separators;
//   name = 1..kMaxStringNameBytes bytes of printable ASCII or UTF-8 (>= 0x80), not '|', and not
//          purely numeric (so that a stream joined mid-frame does not take a value for a name);
//   values = 1..kMaxBvhValues tokens of [0-9 + - . e E n a i f N A I F], each at most 32 bytes;
//   then "||". The whole frame is at most kMaxStringFrameBytes.
StringScanResult scan_bvh_string(const uint8_t* p, size_t n);

// Where a scan that answered NeedMore stopped, so the next scan of the same candidate (with more
// bytes) resumes there instead of starting over: linear time however the bytes trickle in.
struct StringScanState {
    uint32_t at = 0; // bytes already accepted; 0 = start afresh
    uint32_t token_begin = 0;
    uint32_t name_begin = 0;
    uint16_t values = 0;
    uint8_t stage = 0;
    bool numeric = true;
};

// As above; `state` must be fresh ({}) for a new candidate and is updated on NeedMore.
StringScanResult scan_bvh_string(const uint8_t* p, size_t n, StringScanState& state);

} // namespace axis
