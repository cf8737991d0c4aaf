#include "rotation_order.h"

#include <cmath>
#include <glm/gtc/matrix_access.hpp>
#include <glm/mat3x3.hpp>

namespace axis {

namespace {

// Axis index (0 = X, 1 = Y, 2 = Z) of each channel slot, per order.
constexpr int kAxes[6][3] = {
    {0, 1, 2}, // XYZ
    {0, 2, 1}, // XZY
    {1, 0, 2}, // YXZ
    {1, 2, 0}, // YZX
    {2, 0, 1}, // ZXY
    {2, 1, 0}, // ZYX
};

constexpr float kDegToRad = 0.017453292519943295f;
constexpr float kRadToDeg = 57.29577951308232f;

} // namespace

std::string_view to_string(RotationOrder order) {
    switch (order) {
    case RotationOrder::XYZ:
        return "XYZ";
    case RotationOrder::XZY:
        return "XZY";
    case RotationOrder::YXZ:
        return "YXZ";
    case RotationOrder::YZX:
        return "YZX";
    case RotationOrder::ZXY:
        return "ZXY";
    case RotationOrder::ZYX:
        return "ZYX";
    }
    return "YXZ";
}

std::optional<RotationOrder> parse_rotation_order(std::string_view text) {
    if (text.size() != 3) {
        return std::nullopt;
    }
    char up[3];
    for (int i = 0; i < 3; ++i) {
        char c = text[size_t(i)];
        up[i] = (c >= 'a' && c <= 'z') ? char(c - 'a' + 'A') : c;
    }
    for (int o = 0; o < 6; ++o) {
        if (up[0] == "XYZ"[kAxes[o][0]] && up[1] == "XYZ"[kAxes[o][1]] && up[2] == "XYZ"[kAxes[o][2]]) {
            return RotationOrder(o);
        }
    }
    return std::nullopt;
}

glm::quat euler_to_quat(const glm::vec3& channel_degrees, RotationOrder order) {
    const int* axes = kAxes[int(order)];
    glm::quat q(1, 0, 0, 0);
    for (int i = 0; i < 3; ++i) {
        float half = channel_degrees[i] * (0.5f * kDegToRad);
        float c = std::cos(half), s = std::sin(half);
        glm::quat r(c, axes[i] == 0 ? s : 0.0f, axes[i] == 1 ? s : 0.0f, axes[i] == 2 ? s : 0.0f);
        q = q * r;
    }
    return q;
}

glm::vec3 quat_to_euler(const glm::quat& q, RotationOrder order) {
    const int* axes = kAxes[int(order)];
    const int i = axes[0], j = axes[1], k = axes[2];
    // +1 when (i, j, k) is a cyclic permutation of (X, Y, Z).
    const float s = ((j - i + 3) % 3 == 1) ? 1.0f : -1.0f;
    const glm::mat3 m = glm::mat3_cast(glm::normalize(q));
    auto at = [&](int row, int col) { return m[col][row]; }; // glm is column-major
    float sin2 = s * at(i, k);
    sin2 = sin2 > 1.0f ? 1.0f : (sin2 < -1.0f ? -1.0f : sin2);
    glm::vec3 out;
    out[1] = std::asin(sin2);
    if (std::fabs(sin2) < 0.9999995f) {
        out[0] = std::atan2(-s * at(j, k), at(k, k));
        out[2] = std::atan2(-s * at(i, j), at(i, i));
    } else {
        // Gimbal lock: only the sum (or difference) of the outer angles is defined; put it all
        // on the first channel.
        out[0] = std::atan2(s * at(k, j), at(j, j));
        out[2] = 0;
    }
    return out * kRadToDeg;
}

} // namespace axis
