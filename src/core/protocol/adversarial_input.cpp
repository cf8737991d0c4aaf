#include "adversarial_input.h"

#include <cstring>

namespace axis {

namespace {

struct Rng {
    uint32_t state;
    uint32_t next() {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return state;
    }
};

void put(std::vector<uint8_t>& out, std::string_view text) {
    out.insert(out.end(), text.begin(), text.end());
}

} // namespace

std::string_view to_string(AdversarialInput kind) {
    switch (kind) {
    case AdversarialInput::RandomBytes:
        return "random_bytes";
    case AdversarialInput::ValueRun:
        return "value_run";
    case AdversarialInput::DigitText:
        return "digit_text";
    case AdversarialInput::TokenDense:
        return "token_dense";
    }
    return "unknown";
}

void make_adversarial_input(AdversarialInput kind, size_t size, uint32_t seed, std::vector<uint8_t>& out) {
    Rng rng{seed ? seed : 0x9E3779B9u};
    out.clear();
    out.reserve(size + 16384);
    switch (kind) {
    case AdversarialInput::RandomBytes:
        while (out.size() < size) {
            out.push_back(uint8_t(rng.next() >> 7));
        }
        break;
    case AdversarialInput::ValueRun:
        while (out.size() < size) {
            put(out, "1 a ");
        }
        break;
    case AdversarialInput::DigitText: {
        // Each piece keeps some candidates alive for long: indices of up to 14 digits, names that
        // are also values, separator runs up to a whole frame long, lone bars.
        static const std::string_view kWords[] = {"nan", "a", "Fa", "inf", "-1.5e3", "NaN", "|", "e"};
        while (out.size() < size) {
            const uint32_t r = rng.next();
            switch (r % 8) {
            case 0:
            case 1:
            case 2:
                for (uint32_t k = 0, n = 1 + (r >> 3) % 14; k < n; ++k) {
                    out.push_back(uint8_t('0' + (rng.next() >> 9) % 10));
                }
                break;
            case 3:
                out.insert(out.end(), (r >> 3) % 64 == 0 ? 9000 : 1 + (r >> 3) % 3, ' ');
                break;
            case 4:
                out.push_back((r >> 3) % 2 ? '\t' : 0);
                break;
            default:
                put(out, kWords[(r >> 3) % 8]);
                out.push_back(' ');
                break;
            }
        }
        break;
    }
    case AdversarialInput::TokenDense: {
        static const uint8_t kBytes[] = {0xFF, 0xDD, 0xCF, 0xDC, 0x88, 0xAA, 0xBB, 0xEE, 0x99, 0xEC, 0xDF,
                                         0xD4, 0xE4, 0x4A, '0',  '1',  '7',  ' ',  '|',  'a',  0x00};
        while (out.size() < size) {
            out.push_back(kBytes[(rng.next() >> 5) % sizeof kBytes]);
        }
        break;
    }
    }
    out.resize(size);
}

} // namespace axis
