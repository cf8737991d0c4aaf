// The character's frame of a rig: which way, in the rig's own skeleton space, is the character's
// left, up and forward, and how long one skeleton unit is.
//
// The performer's motion is measured in Axis space (X left, Y up, Z forward). A rig's skeleton space
// is often something else: a glTF exported from Blender with an FBX armature has an "Armature" node
// rotated 90 degrees about X and scaled 0.01 above the Skeleton3D, so its skeleton space is Z up, in
// centimetres; other rigs face -Z or +-X. Applying the performer's world-space deltas unchanged in
// such a space turns every motion about the wrong axis. The retargeter therefore conjugates each
// delta by the rig frame's rotation (character frame -> skeleton space) and scales the hips motion
// by its unit.
//
// Detection (RigFrameMode::Auto) reads the landmarks of the rig's rest pose (up = Hips -> Head,
// left = right thigh -> left thigh, forward = left x up) and squares the result to the axes of the
// model root (the node the skeleton-to-model transform leads to) when it is within 30 degrees of
// them, so a spine that leans a little in the rest pose does not tilt the frame. The model's own
// placement in the world never enters: the motion follows the character's own facing.
#pragma once

#include "bone_mapping.h"
#include "bone_transform.h"
#include "target_skeleton.h"

#include <glm/gtc/quaternion.hpp>
#include <string>

namespace axis {

enum class RigFrameMode {
    Auto,      // the rest pose's landmarks, squared to the model root's axes when close (default);
               // the model root's axes when the rest pose's up is not within 30 degrees of an axis
    RestPose,  // the rest pose's landmarks exactly as they are
    ModelRoot, // the model root's axes: +Y up, +Z forward (the glTF and SkeletonProfileHumanoid rule)
    Skeleton,  // the raw skeleton space, +Y up, +Z forward, ignoring the node transforms' rotation
};

struct RigFrame {
    // Character frame (X left, Y up, Z forward, as Axis space) -> skeleton space.
    glm::quat rotation{1, 0, 0, 0};
    // The length of one skeleton-space unit in the model root's units (metres): 0.01 for an
    // armature scaled 0.01. Converts metres of hips motion into skeleton units.
    float metres_per_unit = 1;
    // True when the rest-pose landmarks were found (Auto and RestPose); false means the frame came
    // from the node transforms alone.
    bool from_rest_pose = false;
    // For people: e.g. "up +Z, forward -Y (armature rotated, scale 0.01)".
    std::string description;

    glm::vec3 up() const { return rotation * glm::vec3(0, 1, 0); }
    glm::vec3 forward() const { return rotation * glm::vec3(0, 0, 1); }
    glm::vec3 left() const { return rotation * glm::vec3(1, 0, 0); }
};

// `rest` holds the global (skeleton-space) transforms of the rig's rest pose; `skeleton_to_model`
// is the transform of the skeleton in its model root (the Godot node chain between them, identity
// for a rig with no such chain). `kind` names the source bones of `mapping`.
RigFrame detect_rig_frame(const TargetSkeleton& target, const TargetPose& rest, const BoneMapping& mapping,
                          SkeletonKind kind, const BoneTransform& skeleton_to_model, RigFrameMode mode);

// "+X", "-Z", or "(0.71, 0.00, -0.71)" for a direction off the axes.
std::string describe_direction(const glm::vec3& direction);

} // namespace axis
