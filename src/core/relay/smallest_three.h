// Smallest-three quaternion quantisation: the index of the largest component (2 bits) and the
// other three, each in [-1/sqrt2, 1/sqrt2], in `bits` bits; the largest is rebuilt from unit
// length (its sign is made positive first: q and -q are the same rotation).
#pragma once

#include <cstdint>
#include <glm/gtc/quaternion.hpp>

namespace axis::relay {

// 2 + 3 * bits bits, low bits first: index, then the three components in x, y, z, w order.
uint64_t pack_smallest_three(const glm::quat& q, int bits);
// False for a code no encoder writes (the three small components longer than a unit quaternion
// allows), so a crafted packet cannot produce a non-rotation. Always writes a unit quaternion.
bool unpack_smallest_three(uint64_t code, int bits, glm::quat& out);

} // namespace axis::relay
