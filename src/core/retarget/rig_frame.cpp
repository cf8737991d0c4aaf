#include "rig_frame.h"

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>

namespace axis {

namespace {

// Closer than this to a model axis, a rest-pose direction is taken to mean that axis; an up
// further than this from every axis is not trusted at all (RigFrameMode::Auto).
constexpr float kSquareDegrees = 30;

// The first of `names` that is a mapped source bone, as a target bone index, or -1.
int first_mapped(const BoneMapping& mapping, SkeletonKind kind, std::initializer_list<const char*> names) {
    for (const char* name : names) {
        int s = find_bone(kind, name);
        if (s >= 0 && mapping.target[size_t(s)] >= 0) {
            return mapping.target[size_t(s)];
        }
    }
    return -1;
}

// The signed unit axis nearest to `v` (unit length) when within kSquareDegrees, else `v`.
// `skip` (0..2, or -1) is an axis that may not be chosen (the one already taken by up).
glm::vec3 square(const glm::vec3& v, int skip) {
    int best = -1;
    for (int a = 0; a < 3; ++a) {
        if (a != skip && (best < 0 || std::fabs(v[a]) > std::fabs(v[best]))) {
            best = a;
        }
    }
    if (std::fabs(v[best]) < std::cos(glm::radians(kSquareDegrees))) {
        return v;
    }
    glm::vec3 axis(0);
    axis[best] = v[best] > 0 ? 1.0f : -1.0f;
    return axis;
}

int axis_index(const glm::vec3& v) {
    for (int a = 0; a < 3; ++a) {
        if (std::fabs(std::fabs(v[a]) - 1) < 1e-6f) {
            return a;
        }
    }
    return -1;
}

// The rotation whose columns are left, up and forward (an orthonormal right-handed frame).
glm::quat frame_rotation(const glm::vec3& up, const glm::vec3& forward) {
    glm::vec3 left = glm::normalize(glm::cross(up, forward));
    glm::mat3 m(left, up, glm::normalize(glm::cross(left, up)));
    return glm::normalize(glm::quat_cast(m));
}

} // namespace

std::string describe_direction(const glm::vec3& d) {
    static const char* const names[3] = {"X", "Y", "Z"};
    for (int a = 0; a < 3; ++a) {
        if (std::fabs(d[a]) > std::cos(glm::radians(1.0f))) {
            return std::string(d[a] > 0 ? "+" : "-") + names[a];
        }
    }
    char text[64];
    std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f)", double(d.x), double(d.y), double(d.z));
    return text;
}

RigFrame detect_rig_frame(const TargetSkeleton& target, const TargetPose& rest, const BoneMapping& mapping,
                          SkeletonKind kind, const BoneTransform& skeleton_to_model, RigFrameMode mode) {
    RigFrame frame;
    const glm::quat to_model = glm::normalize(skeleton_to_model.rotation);
    const glm::quat to_skeleton = glm::conjugate(to_model);
    const glm::vec3 s = glm::abs(skeleton_to_model.scale);
    frame.metres_per_unit = (s.x + s.y + s.z) / 3;
    if (!(frame.metres_per_unit > 1e-9f)) {
        frame.metres_per_unit = 1;
    }

    // Directions in model-root space.
    glm::vec3 up(0, 1, 0), forward(0, 0, 1);
    std::string note;
    if (mode == RigFrameMode::Auto || mode == RigFrameMode::RestPose) {
        const int n = target.size();
        auto position = [&](int b) { return rest.global[size_t(b)].position; };
        const int hips = first_mapped(mapping, kind, {"Hips"});
        const int head = first_mapped(mapping, kind, {"Head", "Neck1", "Neck", "Spine3", "Spine2", "Spine1"});
        int left = first_mapped(mapping, kind, {"LeftUpLeg"});
        int right = first_mapped(mapping, kind, {"RightUpLeg"});
        if (left < 0 || right < 0) {
            left = first_mapped(mapping, kind, {"LeftArm", "LeftShoulder"});
            right = first_mapped(mapping, kind, {"RightArm", "RightShoulder"});
        }
        const bool have = hips >= 0 && head >= 0 && left >= 0 && right >= 0 && hips < n && head < n &&
                          left < n && right < n && int(rest.global.size()) == n;
        glm::vec3 u(0), l(0);
        if (have) {
            u = to_model * (position(head) - position(hips));
            l = to_model * (position(left) - position(right));
        }
        if (glm::length(u) > 1e-9f && glm::length(l) > 1e-9f) {
            u = glm::normalize(u);
            l = l - glm::dot(l, u) * u;
        }
        if (glm::length(u) > 1e-9f && glm::length(l) > 1e-6f * glm::length(u) + 1e-12f) {
            l = glm::normalize(l);
            glm::vec3 f = glm::normalize(glm::cross(l, u));
            bool use = true;
            if (mode == RigFrameMode::Auto) {
                const glm::vec3 squared = square(u, -1);
                if (axis_index(squared) < 0) {
                    // Up far from every model axis: the rest pose is not a standing pose (or not a
                    // humanoid's), so it says nothing reliable about the character's frame.
                    note = "model root axes: the rest pose's up " + describe_direction(u) + " is not upright";
                    use = false;
                }
                u = squared;
                f = f - glm::dot(f, u) * u; // perpendicular to the (squared) up
                if (glm::length(f) < 1e-6f) {
                    f = glm::cross(l, u);
                }
                f = square(glm::normalize(f), axis_index(u));
            } else {
                note = "rest pose as it is";
            }
            if (use) {
                up = u;
                forward = f;
                frame.from_rest_pose = true;
            }
        } else {
            note = "model root axes: Hips, Head and the thighs or arms are not mapped";
        }
    } else if (mode == RigFrameMode::ModelRoot) {
        note = "model root axes";
    }

    if (mode == RigFrameMode::Skeleton) {
        frame.rotation = glm::quat(1, 0, 0, 0);
        note = "raw skeleton space";
    } else {
        frame.rotation = to_skeleton * frame_rotation(up, forward);
    }

    // Why the frame is what it is, in words.
    std::string why;
    auto add = [&why](const std::string& part) { why += (why.empty() ? "" : ", ") + part; };
    if (!note.empty()) {
        add(note);
    }
    if (mode != RigFrameMode::Skeleton && std::fabs(to_model.w) < std::cos(glm::radians(0.05f))) {
        add("armature rotated");
    }
    if (std::fabs(frame.metres_per_unit - 1) > 1e-4f) {
        char text[48];
        std::snprintf(text, sizeof text, "scale %g", double(frame.metres_per_unit));
        add(text);
    }
    const glm::vec3 model_forward = to_model * frame.forward();
    if (mode != RigFrameMode::Skeleton && describe_direction(model_forward) != "+Z") {
        add("faces " + describe_direction(model_forward) + " in the model");
    }
    frame.description =
        "up " + describe_direction(frame.up()) + ", forward " + describe_direction(frame.forward());
    if (!why.empty()) {
        frame.description += " (" + why + ")";
    }
    return frame;
}

} // namespace axis
