// The Axis source pose as Godot XR body-tracker joints (docs/xr_trackers.md is the reference).
//
//   axis::XrBodyMap map;
//   map.setup(source_skeleton, reference, &error);  // once; reference: see below
//   axis::XrBodyPose xr;
//   map.convert(source_pose, xr);                   // every frame; never allocates
//   // xr.rotation / xr.position / xr.flags per XRBodyTracker joint, in the source's space (metres)
//
// XRBodyModifier3D sets each bone's pose to parent_joint^-1 * joint, so a joint's transform is the
// skeleton-space pose of that bone on a Godot humanoid (SkeletonProfileHumanoid) rig. The Axis
// source pose is given relative to the Axis T-pose, and the profile's reference pose is a T-pose
// too, so joint j driven by Axis bone i is
//     rotation_j = S_i * R_j     position_j = P_i
// with S_i, P_i the bone's global rotation and position and R_j the global rotation of j's bone in
// the profile's reference pose (the "reference" argument of setup()).
#pragma once

#include "core/retarget/source_pose.h"
#include "core/retarget/source_skeleton.h"
#include "xr_joint.h"

#include <array>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string>

namespace axis {

struct XrBodyPose {
    std::array<glm::quat, kXrBodyJointCount> rotation;
    std::array<glm::vec3, kXrBodyJointCount> position;
    std::array<uint32_t, kXrBodyJointCount> flags; // XrJointFlag bits

    XrBodyPose();
};

// How a joint is computed from the source pose.
enum class XrJointRule : uint8_t {
    Bone,   // an Axis bone's global transform
    Offset, // estimated: an Axis bone's position plus a fixed offset turned with it (tips, toes)
    Palm,   // half way between a metacarpal and its proximal, turned with the metacarpal
    Root,   // the hips on the floor, turned about +Y only with the hips' heading
};

struct XrJointSource {
    XrJointRule rule = XrJointRule::Bone;
    int bone = -1;        // the Axis bone whose global rotation drives the joint
    int second_bone = -1; // Palm: the proximal bone
    glm::vec3 offset{0};  // Offset: in the T-pose frame, metres
};

class XrBodyMap {
  public:
    // reference[j]: global rotation of joint j's bone in SkeletonProfileHumanoid's reference pose;
    // for the joints the profile has no bone for, that of reference_joint(j). False (with a message)
    // when an Axis bone the table names is missing from the skeleton.
    bool setup(const SourceSkeleton& skeleton, const std::array<glm::quat, kXrBodyJointCount>& reference,
               std::string* error = nullptr);
    void convert(const SourcePose& pose, XrBodyPose& out) const;

    const XrJointSource& source(int joint) const { return sources_[size_t(joint)]; }

    // The joint whose profile bone gives joint `joint` its reference rotation: the joint itself, or
    // for joints SkeletonProfileHumanoid lacks (head tip, palms, wrists, finger metacarpals and tips)
    // the neighbour they are drawn along (head, hand, proximal, distal).
    static int reference_joint(int joint);

    // The rotation about +Y that turns +Z (the character's forward) onto the hips' heading on the
    // floor; stays defined when the performer bends over or lies down.
    static glm::quat heading(const glm::quat& hips_rotation);

  private:
    std::array<XrJointSource, kXrBodyJointCount> sources_{};
    std::array<glm::quat, kXrBodyJointCount> reference_{};
};

} // namespace axis
