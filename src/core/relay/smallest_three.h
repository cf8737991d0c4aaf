// Smallest-three quaternion quantisation: the index of the largest component and the other three,
// each in [-1/sqrt2, 1/sqrt2] on `levels` evenly spaced values, as one mixed-radix number
// index + 4 * (a + levels * (b + levels * c)), below 4 * levels^3. Mixed radix instead of a
// power of two per component: the levels that fit a bit budget are not limited to powers of two
// (relay_format.h). The largest component is rebuilt from unit length (its sign is made positive
// first: q and -q are the same rotation).
#pragma once

#include <cstdint>
#include <glm/gtc/quaternion.hpp>

namespace axis::relay {

// The most levels per component whose codes fit `bits` bits: 4 * levels^3 <= 2^bits.
constexpr uint32_t smallest_three_levels(int bits) {
    uint64_t n = 2;
    while (4 * (n + 1) * (n + 1) * (n + 1) <= (uint64_t(1) << bits)) {
        ++n;
    }
    return uint32_t(n);
}

// The code of q: the three small components in x, y, z, w order (a first), skipping the largest.
uint64_t pack_smallest_three(const glm::quat& q, uint32_t levels);
// False for a code no encoder writes (at or above 4 * levels^3, or the three small components
// longer than a unit quaternion allows), so a crafted packet cannot produce a non-rotation.
// Always writes a unit quaternion.
bool unpack_smallest_three(uint64_t code, uint32_t levels, glm::quat& out);

} // namespace axis::relay
