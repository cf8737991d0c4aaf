// Euler rotation orders of the BVH channels and their conversion to quaternions.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string_view>

namespace axis {

// Named by channel order: YXZ means the three values are Yrotation, Xrotation, Zrotation.
enum class RotationOrder { XYZ, XZY, YXZ, YZX, ZXY, ZYX };

constexpr RotationOrder kDefaultRotationOrder = RotationOrder::YXZ;

std::string_view to_string(RotationOrder order);
std::optional<RotationOrder> parse_rotation_order(std::string_view text);

// Angles in degrees, in channel order. R = R(first) * R(second) * R(third), the BVH convention.
glm::quat euler_to_quat(const glm::vec3& channel_degrees, RotationOrder order);

// The inverse: channel-order degrees whose euler_to_quat gives back q (up to sign).
glm::vec3 quat_to_euler(const glm::quat& q, RotationOrder order);

} // namespace axis
