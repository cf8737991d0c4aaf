// PropPose: a rigid body of one frame (a prop Axis Studio tracks, sent in generation C frames,
// protocol.md §2.4) in Godot's space, ready for a node to follow. PropPoses holds those of one
// frame: PerformerFrame carries them, so a prop reads its own body out of the frame the receive
// thread decoded once instead of copying the whole BVH frame.
#pragma once

#include "core/protocol/gen_c_sections.h"

#include <array>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace axis {

struct PropPose {
    int32_t id = 0;                 // RigidBody::id, the key a prop node is set to
    glm::vec3 position{0};          // metres, Godot space
    glm::quat rotation{1, 0, 0, 0}; // normalised (the wire's is not)
};

// The body in Godot's space (core/retarget/axis_space.h), its rotation normalised; a rotation
// too short to normalise becomes the identity.
PropPose prop_pose(const RigidBody& body);

struct PropPoses {
    uint32_t count = 0; // as many as the frame kept (GenCSections::rigid_count)
    std::array<PropPose, kKeptRigidBodies> bodies{};

    // Fills from a frame's sections (none when the frame is not generation C). No allocation.
    void assign(const GenCSections& sections);
    // The body with that id, or nullptr when the frame does not carry it.
    const PropPose* find(int32_t id) const;
};

} // namespace axis
