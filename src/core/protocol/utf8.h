// UTF-8 validation, the one home for it: names and texts from the network are checked here
// before they are printed as JSON or used as file names.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace axis {

// Length of the valid UTF-8 sequence at s[0..n) (and its code point), or 0 when the bytes there
// are not valid UTF-8 (overlong forms, surrogates and values past U+10FFFF included).
inline size_t utf8_sequence(const unsigned char* s, size_t n, uint32_t* code_point = nullptr) {
    uint32_t cp = 0;
    const unsigned char c = s[0];
    size_t len;
    if (c < 0x80) {
        if (code_point) {
            *code_point = c;
        }
        return 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
        len = 2;
        cp = c & 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        cp = c & 0x0F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        cp = c & 0x07;
    } else {
        return 0;
    }
    if (n < len) {
        return 0;
    }
    for (size_t i = 1; i < len; ++i) {
        if ((s[i] & 0xC0) != 0x80) {
            return 0;
        }
        cp = cp << 6 | (s[i] & 0x3F);
    }
    if ((len == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) ||
        (len == 4 && (cp < 0x10000 || cp > 0x10FFFF))) {
        return 0;
    }
    if (code_point) {
        *code_point = cp;
    }
    return len;
}

// Length (1-4) of the valid UTF-8 sequence at s[0..n), or 0. n must be at least 1.
inline size_t utf8_sequence_length(const unsigned char* s, size_t n) {
    return utf8_sequence(s, n);
}

inline bool is_valid_utf8(std::string_view text) {
    const auto* s = reinterpret_cast<const unsigned char*>(text.data());
    for (size_t i = 0; i < text.size();) {
        const size_t len = utf8_sequence_length(s + i, text.size() - i);
        if (len == 0) {
            return false;
        }
        i += len;
    }
    return true;
}

} // namespace axis
