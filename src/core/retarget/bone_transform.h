// A bone transform as Godot stores it: rotation, position and scale, local to the parent bone.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace axis {

struct BoneTransform {
    glm::quat rotation{1, 0, 0, 0}; // glm's constructor order is (w, x, y, z)
    glm::vec3 position{0};          // metres
    glm::vec3 scale{1};
};

// Where a child's origin lands in the parent's space: the parent's position plus its rotated,
// scaled offset. The one composition rule for positions (compose() and compose_chain()).
inline glm::vec3 compose_position(const glm::quat& parent_rotation, const glm::vec3& parent_position,
                                  const glm::vec3& parent_scale, const glm::vec3& child_position) {
    return parent_position + parent_rotation * (parent_scale * child_position);
}

// parent * child, with Godot's Transform3D semantics (basis = R * S). Exact for uniform scale,
// which is all that bone rests use in practice.
inline BoneTransform compose(const BoneTransform& parent, const BoneTransform& child) {
    BoneTransform out;
    out.rotation = parent.rotation * child.rotation;
    out.position = compose_position(parent.rotation, parent.position, parent.scale, child.position);
    out.scale = parent.scale * child.scale;
    return out;
}

} // namespace axis
