// Byte streams that are worst cases for the framer, so benchmarks and tests measure the same ones.
// Each makes the framer look hard at nearly every byte; frames in them are rare accidents.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace axis {

enum class AdversarialInput : uint8_t {
    RandomBytes, // the baseline: uniformly random bytes
    ValueRun,    // "1 a 1 a ...": every digit starts a string candidate whose values run on
    DigitText,   // digit-heavy text: digit runs, long separator runs, value-like words, bars
    TokenDense,  // binary token bytes, digits and separators packed together
};

constexpr AdversarialInput kAdversarialInputs[] = {AdversarialInput::ValueRun, AdversarialInput::DigitText,
                                                   AdversarialInput::TokenDense};

// "random_bytes", "value_run", "digit_text", "token_dense".
std::string_view to_string(AdversarialInput kind);

// Replaces `out` with `size` bytes of that kind; deterministic for a given seed.
void make_adversarial_input(AdversarialInput kind, size_t size, uint32_t seed, std::vector<uint8_t>& out);

} // namespace axis
