// The joint sets of Godot's XRBodyTracker and XRHandTracker, and the Godot humanoid bone name each
// joint drives in XRBodyModifier3D / XRHandModifier3D. The numbers are Godot's own enum values
// (XRBodyTracker::Joint, XRHandTracker::HandJoint); src/godot static_asserts that they agree.
#pragma once

#include <cstdint>
#include <string_view>

namespace axis {

constexpr int kXrBodyJointCount = 76; // XRBodyTracker::JOINT_MAX
constexpr int kXrHandJointCount = 26; // XRHandTracker::HAND_JOINT_MAX

namespace xr_joint {
// Body joints before the hands (XRBodyTracker::Joint).
enum : int {
    Root,
    Hips,
    Spine,
    Chest,
    UpperChest,
    Neck,
    Head,
    HeadTip,
    LeftShoulder,
    LeftUpperArm,
    LeftLowerArm,
    RightShoulder,
    RightUpperArm,
    RightLowerArm,
    LeftUpperLeg,
    LeftLowerLeg,
    LeftFoot,
    LeftToes,
    RightUpperLeg,
    RightLowerLeg,
    RightFoot,
    RightToes,
    LeftHand,       // then the 26 joints of the left hand, in XRHandTracker order from Palm
    RightHand = 49, // then the 26 joints of the right hand
};
} // namespace xr_joint

namespace xr_hand_joint {
// XRHandTracker::HandJoint. Fingers: 0 thumb, 1 index, 2 middle, 3 ring, 4 pinky.
enum : int { Palm, Wrist, ThumbMetacarpal, ThumbProximal, ThumbDistal, ThumbTip, IndexMetacarpal };
// The first joint of a finger (its metacarpal) and of each segment after it.
constexpr int finger_base(int finger) {
    return finger == 0 ? ThumbMetacarpal : IndexMetacarpal + 5 * (finger - 1);
}
// Segments per finger: the thumb has metacarpal, proximal, distal, tip; the others add intermediate.
constexpr int finger_segments(int finger) {
    return finger == 0 ? 4 : 5;
}
} // namespace xr_hand_joint

enum class XrSide { Left, Right };

// The body joint that carries hand joint `hand_joint` of that side (XRBodyTracker lists each hand's
// joints after its Hand joint, in XRHandTracker order).
constexpr int xr_body_joint_of_hand(XrSide side, int hand_joint) {
    return (side == XrSide::Left ? xr_joint::LeftHand : xr_joint::RightHand) + 1 + hand_joint;
}

// XRBodyTracker::JointFlags and XRHandTracker::HandJointFlags share these values.
enum XrJointFlag : uint32_t {
    kXrOrientationValid = 1,
    kXrOrientationTracked = 2,
    kXrPositionValid = 4,
    kXrPositionTracked = 8,
};
constexpr uint32_t kXrJointTracked =
    kXrOrientationValid | kXrOrientationTracked | kXrPositionValid | kXrPositionTracked;
constexpr uint32_t kXrJointEstimated = kXrOrientationValid | kXrPositionValid;

// The bone XRBodyModifier3D drives from body joint `joint` ("Root", "Hips", ..., "LeftIndexMetacarpal",
// "RightLittleTip"): SkeletonProfileHumanoid names, plus the few joints the profile has no bone for.
std::string_view xr_joint_bone_name(int joint);

} // namespace axis
