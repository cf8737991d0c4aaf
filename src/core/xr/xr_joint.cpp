#include "xr_joint.h"

#include <array>
#include <string>

namespace axis {

namespace {

const std::array<std::string, kXrBodyJointCount>& joint_names() {
    static const std::array<std::string, kXrBodyJointCount> names = [] {
        std::array<std::string, kXrBodyJointCount> n;
        static const char* body[] = {
            "Root",          "Hips",          "Spine",        "Chest",        "UpperChest",   "Neck",
            "Head",          "HeadTip",       "LeftShoulder", "LeftUpperArm", "LeftLowerArm", "RightShoulder",
            "RightUpperArm", "RightLowerArm", "LeftUpperLeg", "LeftLowerLeg", "LeftFoot",     "LeftToes",
            "RightUpperLeg", "RightLowerLeg", "RightFoot",    "RightToes",
        };
        for (int i = 0; i < xr_joint::LeftHand; ++i) {
            n[size_t(i)] = body[i];
        }
        // XRHandModifier3D's names; the body modifier uses the same ones with the side in front.
        static const char* hand[] = {"Palm", "Wrist"};
        static const char* fingers[] = {"Thumb", "Index", "Middle", "Ring", "Little"};
        static const char* thumb_segments[] = {"Metacarpal", "Proximal", "Distal", "Tip"};
        static const char* finger_segments[] = {"Metacarpal", "Proximal", "Intermediate", "Distal", "Tip"};
        for (XrSide side : {XrSide::Left, XrSide::Right}) {
            const std::string prefix = side == XrSide::Left ? "Left" : "Right";
            n[size_t(xr_body_joint_of_hand(side, -1))] = prefix + "Hand";
            for (int h = 0; h < 2; ++h) {
                n[size_t(xr_body_joint_of_hand(side, h))] = prefix + hand[h];
            }
            for (int f = 0; f < 5; ++f) {
                for (int s = 0; s < xr_hand_joint::finger_segments(f); ++s) {
                    n[size_t(xr_body_joint_of_hand(side, xr_hand_joint::finger_base(f) + s))] =
                        prefix + fingers[f] + (f == 0 ? thumb_segments[s] : finger_segments[s]);
                }
            }
        }
        return n;
    }();
    return names;
}

} // namespace

std::string_view xr_joint_bone_name(int joint) {
    if (joint < 0 || joint >= kXrBodyJointCount) {
        return {};
    }
    return joint_names()[size_t(joint)];
}

} // namespace axis
