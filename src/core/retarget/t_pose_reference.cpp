#include "t_pose_reference.h"

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <string_view>

namespace axis {

namespace {

// The shortest rotation taking unit `a` to unit `b`.
glm::quat arc(const glm::vec3& a, const glm::vec3& b) {
    const float d = glm::dot(a, b);
    if (d < -0.999999f) {
        glm::vec3 perp = glm::cross(a, std::fabs(a.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
        return glm::angleAxis(glm::pi<float>(), glm::normalize(perp));
    }
    const glm::vec3 c = glm::cross(a, b);
    return glm::normalize(glm::quat(1 + d, c.x, c.y, c.z));
}

float angle_between(const glm::vec3& a, const glm::vec3& b) {
    return glm::degrees(std::acos(glm::clamp(glm::dot(a, b), -1.0f, 1.0f)));
}

bool starts_with(std::string_view s, std::string_view p) {
    return s.substr(0, p.size()) == p;
}
bool ends_with(std::string_view s, std::string_view p) {
    return s.size() >= p.size() && s.substr(s.size() - p.size()) == p;
}

// Bones whose rest the automatic T-pose keeps: the root of the body (its facing is the rig frame's),
// the collar bones (a rig's clavicles are its own design), and the ends without a direction in Axis.
bool keeps_rest(std::string_view name) {
    return name == "Hips" || name == "Head" || ends_with(name, "Shoulder") || ends_with(name, "Foot");
}

// Finger ends (Thumb3, Index3 ...): no child in Axis, pointing on along their parent's direction.
bool finger_end(std::string_view name) {
    return name.find("Hand") != std::string_view::npos && name.size() > 4 && !ends_with(name, "Hand");
}

} // namespace

TPoseReference automatic_t_pose(const SourceSkeleton& source, const TargetSkeleton& target,
                                const std::vector<int>& order, const TargetPose& rest,
                                const BoneMapping& mapping, const RigFrame& frame) {
    TPoseReference out;
    out.local = target.rests;
    const int n = target.size();
    const BoneTable& table = bone_table(source.kind);
    if (int(rest.global.size()) != n || int(order.size()) != n) {
        out.rest_shape = "not measured: no rest pose";
        return out;
    }

    // The Axis T-pose: joint positions from the rest offsets (every rotation identity).
    std::array<glm::vec3, kBoneCount> axis_pos{};
    std::array<std::vector<int>, kBoneCount> children;
    for (int s = 0; s < kBoneCount; ++s) {
        const int p = source.parents[size_t(s)];
        axis_pos[size_t(s)] = (p < 0 ? glm::vec3(0) : axis_pos[size_t(p)]) + source.rest_offsets[size_t(s)];
        if (p >= 0) {
            children[size_t(p)].push_back(s);
        }
    }
    // The child a bone points at: the centre one for a centre bone (the spine goes on to the neck,
    // not to a shoulder), the middle finger's chain for a hand, else the only one.
    auto pointed_child = [&](int s) {
        const std::vector<int>& c = children[size_t(s)];
        if (c.empty()) {
            return -1;
        }
        const std::string_view name = table.names[size_t(s)];
        for (int k : c) {
            const std::string_view cn = table.names[size_t(k)];
            const bool centre = !starts_with(cn, "Left") && !starts_with(cn, "Right");
            const bool centre_parent = !starts_with(name, "Left") && !starts_with(name, "Right");
            if ((centre_parent && centre) || cn.find("Middle") != std::string_view::npos) {
                return k;
            }
        }
        return c.size() == 1 ? c[0] : -1;
    };

    // Per target bone: the Axis direction it is to take (character frame) and its own direction
    // local to its rest rotation.
    std::vector<glm::vec3> want(size_t(n), glm::vec3(0)), own(size_t(n), glm::vec3(0));
    std::vector<bool> corrected(size_t(n), false);
    auto local_direction = [&](int j, const glm::vec3& to) {
        const glm::vec3 v = to - rest.global[size_t(j)].position;
        return glm::conjugate(rest.global[size_t(j)].rotation) * v;
    };
    for (int s = 0; s < kBoneCount; ++s) {
        const int j = mapping.target[size_t(s)];
        const std::string_view name = table.names[size_t(s)];
        if (j < 0 || j >= n || keeps_rest(name)) {
            continue;
        }
        glm::vec3 axis_dir(0), dir(0);
        int partner = -1;
        for (int c = pointed_child(s); c >= 0; c = pointed_child(c)) {
            if (mapping.target[size_t(c)] >= 0 && mapping.target[size_t(c)] < n) {
                partner = c;
                break;
            }
        }
        if (partner >= 0) {
            axis_dir = axis_pos[size_t(partner)] - axis_pos[size_t(s)];
            dir = local_direction(j, rest.global[size_t(mapping.target[size_t(partner)])].position);
        } else if (finger_end(name) && children[size_t(s)].empty()) {
            // The last phalanx points on, as Axis's does from its parent; the rig's along its tip.
            int tip = -1;
            for (int t = 0; t < n && tip < 0; ++t) {
                tip = target.parents[size_t(t)] == j ? t : -1;
            }
            if (tip < 0) {
                continue;
            }
            axis_dir = source.rest_offsets[size_t(s)];
            dir = local_direction(j, rest.global[size_t(tip)].position);
        }
        if (glm::length(axis_dir) < 1e-9f || glm::length(dir) < 1e-9f) {
            continue;
        }
        want[size_t(j)] = glm::normalize(frame.rotation * axis_dir);
        own[size_t(j)] = glm::normalize(dir);
        corrected[size_t(j)] = true;
    }

    // How far the rest's upper arms are from the T-pose.
    float off = 0, down = 0;
    int arms = 0;
    for (const char* arm : {"LeftArm", "RightArm"}) {
        const int s = find_bone(source.kind, arm);
        const int j = s >= 0 ? mapping.target[size_t(s)] : -1;
        if (j < 0 || j >= n || !corrected[size_t(j)]) {
            continue;
        }
        const glm::vec3 d = glm::normalize(rest.global[size_t(j)].rotation * own[size_t(j)]);
        off += angle_between(d, want[size_t(j)]);
        down += glm::degrees(std::asin(glm::clamp(-glm::dot(d, frame.up()), -1.0f, 1.0f)));
        ++arms;
    }
    out.measured = arms == 2 && frame.from_rest_pose;
    if (!out.measured) {
        out.rest_shape = arms < 2 ? "not measured: the upper arms and forearms are not mapped"
                                  : "not measured: the rest pose does not give the character's frame";
    }
    out.arms_off_degrees = arms > 0 ? off / float(arms) : 0;
    out.arms_down_degrees = arms > 0 ? down / float(arms) : 0;
    out.rest_is_t_pose = !out.measured || out.arms_off_degrees <= kTPoseToleranceDegrees;
    char text[96];
    if (!out.measured) {
        // rest_shape says why
    } else if (out.rest_is_t_pose) {
        std::snprintf(text, sizeof text, "a T-pose, arms %.0f\u00b0 off", double(out.arms_off_degrees));
    } else if (out.arms_down_degrees >= 70) {
        std::snprintf(text, sizeof text, "arms down %.0f\u00b0", double(out.arms_down_degrees));
    } else if (out.arms_down_degrees >= 10) {
        std::snprintf(text, sizeof text, "an A-pose, arms %.0f\u00b0 down", double(out.arms_down_degrees));
    } else {
        std::snprintf(text, sizeof text, "not a T-pose, arms %.0f\u00b0 off", double(out.arms_off_degrees));
    }
    if (out.measured) {
        out.rest_shape = text;
    }

    // Parents first: each bone inherits its parent's turn, then swings onto its direction.
    TargetPose pose;
    pose.resize(n);
    pose.local = target.rests;
    static const BoneTransform identity;
    for (int j : order) {
        const int p = target.parents[size_t(j)];
        const BoneTransform& parent = p < 0 ? identity : pose.global[size_t(p)];
        BoneTransform& global = pose.global[size_t(j)];
        global = compose(parent, pose.local[size_t(j)]);
        if (!corrected[size_t(j)]) {
            continue;
        }
        const glm::vec3 now = glm::normalize(global.rotation * own[size_t(j)]);
        const glm::quat swing = arc(now, want[size_t(j)]);
        if (angle_between(now, want[size_t(j)]) > 0.01f) {
            ++out.corrected_bones;
        }
        global.rotation = glm::normalize(swing * global.rotation);
        pose.local[size_t(j)].rotation = glm::normalize(glm::conjugate(parent.rotation) * global.rotation);
    }
    out.local = std::move(pose.local);
    return out;
}

} // namespace axis
