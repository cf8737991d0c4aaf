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
};

// Separators inside a string frame: space, tab, and NUL (one emulator sends a NUL after each
// literal it writes).
constexpr bool is_string_separator(uint8_t c) {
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
    uint32_t last_token_begin = 0; // the token before the current one (name or value)
    uint32_t name_begin = 0;
    uint32_t first_binary = 0; // first byte of the name that may start a binary packet (0: none)
    uint16_t values = 0;
    uint8_t stage = 0;
    bool numeric = true;
    bool extends_tail = false; // this candidate's values are being recorded in the StringTail
};

// The value tokens a rejected candidate has already checked, kept for the candidates that follow.
// Text such as "1 a 1 a 1 a ..." makes every digit a candidate whose values run into the same
// bytes; each later candidate picks up the checked run here (knowing how many of its tokens are
// its values) instead of scanning it again, which keeps the framer linear on any input.
// Positions are absolute stream offsets given by the caller.
struct StringTail {
    static constexpr uint32_t kTokens = 512; // more than kMaxBvhValues (static_assert in .cpp)
    bool valid = false;
    uint8_t stage = 0;        // scanner stage at `end`: between values or inside one
    uint64_t begin = 0;       // where the checked value run starts (just after a name)
    uint64_t end = 0;         // checked up to here, exclusive
    uint64_t token_begin = 0; // inside a value at `end`: where it started
    uint64_t pushed = 0;      // value tokens completed in [begin, end); the newest kTokens are kept
    uint64_t cursor = 0;      // first token at or after the previous candidate's name (names only move on)
    uint64_t starts[kTokens]; // start of token k at starts[k % kTokens]
    // The last run of separators after an index, [begin, end): its end may be short of the
    // run's real end when the bytes ran out, which is still a safe place to go on from.
    uint64_t separators_begin = 0, separators_end = 0;

    void clear() {
        valid = false;
        separators_begin = separators_end = 0;
    }
};

// As above; `state` must be fresh ({}) for a new candidate and is updated on NeedMore. With a
// `tail` (and `pos`, the stream offset of p[0]) successive candidates of one stream share their
// checked value runs; candidates must then be scanned in increasing stream order.
StringScanResult scan_bvh_string(const uint8_t* p, size_t n, StringScanState& state,
                                 StringTail* tail = nullptr, uint64_t pos = 0);

} // namespace axis
