#include "bvh_string_scanner.h"

#include "bvh_frame.h"
#include "framer.h"

namespace axis {

namespace {

bool is_digit(uint8_t c) {
    return c >= '0' && c <= '9';
}

bool is_value_char(uint8_t c) {
    switch (c) {
    case '+':
    case '-':
    case '.':
    case 'e':
    case 'E':
    case 'n':
    case 'N':
    case 'a':
    case 'A':
    case 'i':
    case 'I':
    case 'f':
    case 'F':
        return true;
    default:
        return is_digit(c);
    }
}

bool is_numeric_char(uint8_t c) {
    return is_digit(c) || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E';
}

bool is_name_byte(uint8_t c) {
    return (c > ' ' && c < 0x7F && c != '|') || (c >= 0x80 && c != 0xFF);
}

constexpr StringScanResult kNeedMore{StringScan::NeedMore, 0};
constexpr StringScanResult kNot{StringScan::NotAFrame, 0};

} // namespace

StringScanResult scan_bvh_string(const uint8_t* p, size_t n) {
    // Every early return below depends only on bytes already seen, so a NeedMore answer can never
    // turn into a different verdict than the one the whole stream would have given.
    const size_t limit = n < kMaxStringFrameBytes ? n : kMaxStringFrameBytes;
    size_t i = 0;
    while (i < limit && is_digit(p[i])) {
        if (++i > 10) {
            return kNot;
        }
    }
    if (i == 0) {
        return kNot;
    }
    if (i == limit) {
        return n < kMaxStringFrameBytes ? kNeedMore : kNot;
    }
    if (p[i] != ' ' && p[i] != '\t') {
        return kNot;
    }
    while (i < limit && is_string_separator(p[i])) {
        ++i;
    }
    size_t name_begin = i;
    bool numeric = true;
    while (i < limit && is_name_byte(p[i])) {
        numeric = numeric && is_numeric_char(p[i]);
        if (i - name_begin >= kMaxStringNameBytes) {
            return kNot;
        }
        ++i;
    }
    if (i == limit) {
        return n < kMaxStringFrameBytes ? kNeedMore : kNot;
    }
    if (i == name_begin || numeric || !is_string_separator(p[i])) {
        return kNot;
    }
    size_t values = 0;
    for (;;) {
        while (i < limit && is_string_separator(p[i])) {
            ++i;
        }
        if (i == limit) {
            break;
        }
        if (p[i] == '|') {
            if (i + 1 == limit) {
                break;
            }
            if (p[i + 1] != '|' || values == 0) {
                return kNot;
            }
            return {StringScan::Frame, i + 2};
        }
        size_t token_begin = i;
        while (i < limit && is_value_char(p[i])) {
            if (i - token_begin >= 32) {
                return kNot;
            }
            ++i;
        }
        if (i == token_begin) {
            return kNot; // a byte that belongs to no part of the grammar
        }
        if (++values > size_t(kMaxBvhValues)) {
            return kNot;
        }
        if (i == limit) {
            break;
        }
        if (!is_string_separator(p[i]) && p[i] != '|') {
            return kNot;
        }
    }
    return n < kMaxStringFrameBytes ? kNeedMore : kNot;
}

} // namespace axis
