#include "smallest_three.h"

#include <cmath>

namespace axis::relay {

namespace {

constexpr float kRange = 0.70710678118654752f; // 1/sqrt(2): no smaller component exceeds it

// glm::quat stores x, y, z, w; component i of the packed order is that.
float& component(glm::quat& q, int i) {
    return i == 0 ? q.x : i == 1 ? q.y : i == 2 ? q.z : q.w;
}

} // namespace

uint64_t pack_smallest_three(const glm::quat& in, uint32_t levels) {
    glm::quat q = in;
    const float len = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (!(len > 1e-12f) || !std::isfinite(len)) {
        q = glm::quat(1, 0, 0, 0);
    } else {
        q = glm::quat(q.w / len, q.x / len, q.y / len, q.z / len);
    }
    int largest = 0;
    for (int i = 1; i < 4; ++i) {
        if (std::fabs(component(q, i)) > std::fabs(component(q, largest))) {
            largest = i;
        }
    }
    const float sign = component(q, largest) < 0 ? -1.0f : 1.0f;
    const uint32_t max_code = levels - 1;
    uint32_t base[3];
    for (int i = 0, n = 0; i < 4; ++i) {
        if (i == largest) {
            continue;
        }
        float v = component(q, i) * sign;
        v = v < -kRange ? -kRange : (v > kRange ? kRange : v);
        base[n++] = uint32_t(std::lround((v + kRange) / (2 * kRange) * float(max_code)));
    }
    auto code_of = [&](const uint32_t c[3]) {
        return uint64_t(largest) + 4 * (uint64_t(c[0]) + uint64_t(levels) * (c[1] + uint64_t(levels) * c[2]));
    };
    // Rounding each component alone is not the closest code: the rebuilt largest component carries
    // their errors too. The neighbours of the rounded code are tried and the one whose decoded
    // rotation is nearest wins (about 1.6x less worst error, measured in test_pose_packet.cpp).
    uint64_t best = code_of(base);
    float best_error = 1e9f;
    for (int d = 0; d < 27; ++d) {
        uint32_t c[3];
        bool valid = true;
        for (int k = 0, m = d; k < 3; ++k, m /= 3) {
            const int64_t v = int64_t(base[k]) + (m % 3) - 1;
            valid &= v >= 0 && v <= int64_t(max_code);
            c[k] = uint32_t(v);
        }
        glm::quat back;
        if (!valid || !unpack_smallest_three(code_of(c), levels, back)) {
            continue;
        }
        // q and back have the same sign (largest component positive in both): their distance is
        // half the rotation angle between them, to first order, and precise in float.
        const glm::quat e(back.w - q.w * sign, back.x - q.x * sign, back.y - q.y * sign, back.z - q.z * sign);
        const float error = e.w * e.w + e.x * e.x + e.y * e.y + e.z * e.z;
        if (error < best_error) {
            best_error = error;
            best = code_of(c);
        }
    }
    return best;
}

bool unpack_smallest_three(uint64_t code, uint32_t levels, glm::quat& out) {
    const uint64_t n = levels;
    if (levels < 2 || code >= 4 * n * n * n) {
        out = glm::quat(1, 0, 0, 0);
        return false;
    }
    const int largest = int(code % 4);
    code /= 4;
    const float max_code = float(levels - 1);
    glm::quat q(0, 0, 0, 0);
    float sum = 0;
    for (int i = 0; i < 4; ++i) {
        if (i == largest) {
            continue;
        }
        const float v = float(code % n) / max_code * (2 * kRange) - kRange;
        code /= n;
        component(q, i) = v;
        sum += v * v;
    }
    // An encoder's largest component is at least 1/2, so the others hold at most 3/4 (plus
    // rounding). More than that was never a unit quaternion.
    if (sum > 0.7501f) {
        out = glm::quat(1, 0, 0, 0);
        return false;
    }
    component(q, largest) = std::sqrt(1.0f - sum);
    out = glm::normalize(q);
    return true;
}

} // namespace axis::relay
