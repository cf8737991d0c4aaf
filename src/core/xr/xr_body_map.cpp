#include "xr_body_map.h"

#include <cmath>

namespace axis {

namespace {

// The toes sit ahead of and below the ankle. Axis has no toe joint and no foot length, so the offset
// is a proportion of the shin (ankle to knee), the nearest bone whose length the stream gives:
// for the standard 41.9 cm shin, 7 cm down and 14 cm forward.
constexpr float kToeDropPerShin = 0.17f;
constexpr float kToeReachPerShin = 0.33f;

// Axis Studio / Axis Neuron names without the side (both skeletons share them).
const char* const kAxisFingers[] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};

} // namespace

XrBodyPose::XrBodyPose() {
    rotation.fill(glm::quat(1, 0, 0, 0));
    position.fill(glm::vec3(0));
    flags.fill(0);
}

int XrBodyMap::reference_joint(int joint) {
    if (joint == xr_joint::HeadTip) {
        return xr_joint::Head;
    }
    for (XrSide side : {XrSide::Left, XrSide::Right}) {
        const int hand = xr_body_joint_of_hand(side, -1);
        const int h = joint - hand - 1; // hand joint index, when this is one of that side's
        if (h < 0 || h >= kXrHandJointCount) {
            continue;
        }
        if (h == xr_hand_joint::Palm || h == xr_hand_joint::Wrist) {
            return hand;
        }
        for (int f = 0; f < 5; ++f) {
            const int base = xr_hand_joint::finger_base(f);
            const int last = base + xr_hand_joint::finger_segments(f) - 1; // the tip
            if (h == last) {
                return joint - 1; // tip: the distal
            }
            if (f > 0 && h == base) {
                return joint + 1; // metacarpal: the proximal (the profile starts fingers there)
            }
        }
    }
    return joint;
}

glm::quat XrBodyMap::heading(const glm::quat& hips_rotation) {
    const glm::vec3 forward = hips_rotation * glm::vec3(0, 0, 1);
    const glm::vec3 up = hips_rotation * glm::vec3(0, 1, 0);
    // Bending forward tilts `forward` down by as much as it tilts `up` forward; subtracting
    // forward.y * up cancels the tilt, so the heading stays put through a bow, a lean back or lying
    // down (on the front: the head's direction; on the back: the feet's).
    glm::vec3 h = forward - forward.y * up;
    h.y = 0;
    if (glm::dot(h, h) < 1e-8f) {
        return glm::quat(1, 0, 0, 0);
    }
    return glm::angleAxis(std::atan2(h.x, h.z), glm::vec3(0, 1, 0));
}

bool XrBodyMap::setup(const SourceSkeleton& skeleton,
                      const std::array<glm::quat, kXrBodyJointCount>& reference, std::string* error) {
    reference_ = reference;
    sources_ = {};
    std::string missing;
    auto bone = [&](const std::string& name) {
        const int b = find_bone(skeleton.kind, name);
        if (b < 0) {
            missing += (missing.empty() ? "" : ", ") + name;
        }
        return b;
    };
    auto set = [&](int joint, const std::string& name) {
        sources_[size_t(joint)].rule = XrJointRule::Bone;
        sources_[size_t(joint)].bone = bone(name);
    };
    auto set_offset = [&](int joint, int from, const glm::vec3& offset) {
        XrJointSource& s = sources_[size_t(joint)];
        s.rule = XrJointRule::Offset;
        s.bone = from;
        s.offset = offset;
    };
    auto rest_offset = [&](int b) { return b >= 0 ? skeleton.rest_offsets[size_t(b)] : glm::vec3(0); };

    sources_[xr_joint::Root].rule = XrJointRule::Root;
    sources_[xr_joint::Root].bone = bone("Hips");
    set(xr_joint::Hips, "Hips");
    set(xr_joint::Spine, "Spine");
    set(xr_joint::Chest, "Spine1");
    set(xr_joint::UpperChest, "Spine2"); // Axis Neuron's Spine3 and Axis Studio's Neck1 fold into Neck
    set(xr_joint::Neck, "Neck");
    set(xr_joint::Head, "Head");
    {
        // Head tip: the neck's length again, along the head.
        const SourcePose rest = SourcePose::rest(skeleton);
        const int neck = sources_[xr_joint::Neck].bone;
        const int head = sources_[xr_joint::Head].bone;
        if (neck >= 0 && head >= 0) {
            set_offset(xr_joint::HeadTip, head,
                       rest.global_position[size_t(head)] - rest.global_position[size_t(neck)]);
        }
    }
    for (XrSide side : {XrSide::Left, XrSide::Right}) {
        const bool left = side == XrSide::Left;
        const std::string s = left ? "Left" : "Right";
        set(left ? xr_joint::LeftShoulder : xr_joint::RightShoulder, s + "Shoulder");
        set(left ? xr_joint::LeftUpperArm : xr_joint::RightUpperArm, s + "Arm");
        set(left ? xr_joint::LeftLowerArm : xr_joint::RightLowerArm, s + "ForeArm");
        set(left ? xr_joint::LeftUpperLeg : xr_joint::RightUpperLeg, s + "UpLeg");
        set(left ? xr_joint::LeftLowerLeg : xr_joint::RightLowerLeg, s + "Leg");
        const int foot_joint = left ? xr_joint::LeftFoot : xr_joint::RightFoot;
        set(foot_joint, s + "Foot");
        const int foot = sources_[size_t(foot_joint)].bone;
        const float shin = glm::length(rest_offset(foot));
        set_offset(left ? xr_joint::LeftToes : xr_joint::RightToes, foot,
                   glm::vec3(0, -kToeDropPerShin * shin, kToeReachPerShin * shin));

        set(xr_body_joint_of_hand(side, -1), s + "Hand");
        set(xr_body_joint_of_hand(side, xr_hand_joint::Wrist), s + "Hand");
        XrJointSource& palm = sources_[size_t(xr_body_joint_of_hand(side, xr_hand_joint::Palm))];
        palm.rule = XrJointRule::Palm;
        palm.bone = bone(s + "InHandMiddle");
        palm.second_bone = bone(s + "HandMiddle1");
        for (int f = 0; f < 5; ++f) {
            const int base = xr_body_joint_of_hand(side, xr_hand_joint::finger_base(f));
            const std::string finger = kAxisFingers[f];
            int j = base;
            if (f > 0) {
                set(j++, s + "InHand" + finger); // the metacarpal
            }
            for (int k = 1; k <= 3; ++k) {
                set(j++, s + "Hand" + finger + std::to_string(k));
            }
            // Tip: the last phalanx's length again, along it.
            const int distal = sources_[size_t(j - 1)].bone;
            set_offset(j, distal, rest_offset(distal));
        }
    }
    if (!missing.empty()) {
        if (error) {
            *error = "XR body map: the source skeleton has no " + missing;
        }
        return false;
    }
    return true;
}

void XrBodyMap::convert(const SourcePose& pose, XrBodyPose& out) const {
    for (int j = 0; j < kXrBodyJointCount; ++j) {
        const XrJointSource& s = sources_[size_t(j)];
        if (s.bone < 0) {
            out.flags[size_t(j)] = 0;
            continue;
        }
        const glm::quat& rotation = pose.global_rotation[size_t(s.bone)];
        const glm::vec3& position = pose.global_position[size_t(s.bone)];
        switch (s.rule) {
        case XrJointRule::Bone:
            out.rotation[size_t(j)] = rotation * reference_[size_t(j)];
            out.position[size_t(j)] = position;
            out.flags[size_t(j)] = kXrJointTracked;
            break;
        case XrJointRule::Offset:
            out.rotation[size_t(j)] = rotation * reference_[size_t(j)];
            out.position[size_t(j)] = position + rotation * s.offset;
            out.flags[size_t(j)] = kXrJointEstimated;
            break;
        case XrJointRule::Palm:
            out.rotation[size_t(j)] = rotation * reference_[size_t(j)];
            out.position[size_t(j)] = 0.5f * (position + pose.global_position[size_t(s.second_bone)]);
            out.flags[size_t(j)] = kXrJointTracked;
            break;
        case XrJointRule::Root:
            out.rotation[size_t(j)] = heading(rotation) * reference_[size_t(j)];
            out.position[size_t(j)] = glm::vec3(position.x, 0, position.z);
            out.flags[size_t(j)] = kXrJointTracked;
            break;
        }
    }
}

} // namespace axis
