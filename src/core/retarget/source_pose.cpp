#include "source_pose.h"

#include "axis_space.h"
#include "forward_kinematics.h"

namespace axis {

SourcePose::SourcePose() {
    local_rotation.fill(glm::quat(1, 0, 0, 0));
    global_rotation.fill(glm::quat(1, 0, 0, 0));
    local_position.fill(glm::vec3(0));
    global_position.fill(glm::vec3(0));
}

SourcePose SourcePose::rest(const SourceSkeleton& skeleton) {
    SourcePose p;
    p.local_position = skeleton.rest_offsets;
    forward_kinematics(skeleton, p);
    return p;
}

void forward_kinematics(const SourceSkeleton& skeleton, SourcePose& pose) {
    compose_chain(
        IndexOrder{kBoneCount}, skeleton.parents,
        SplitTransforms<const glm::quat, const glm::vec3>{pose.local_rotation.data(),
                                                          pose.local_position.data()},
        SplitTransforms<glm::quat, glm::vec3>{pose.global_rotation.data(), pose.global_position.data()});
}

void pose_from_frame(const SourceSkeleton& skeleton, const BvhFrame& frame, SourcePose& out,
                     OffsetSource offsets) {
    const int n = frame.joint_count() < kBoneCount ? frame.joint_count() : kBoneCount;
    for (int i = 0; i < kBoneCount; ++i) {
        if (i < n) {
            out.local_rotation[size_t(i)] = axis_to_godot_rotation(frame.rotation(i, skeleton.order));
        } else {
            out.local_rotation[size_t(i)] = glm::quat(1, 0, 0, 0);
        }
        if (i == 0 && n > 0) {
            out.local_position[0] = axis_to_godot_position(frame.position(0));
        } else if (offsets == OffsetSource::Stream && i < n && frame.has_position(i)) {
            out.local_position[size_t(i)] = axis_to_godot_position(frame.position(i));
        } else {
            out.local_position[size_t(i)] = skeleton.rest_offsets[size_t(i)];
        }
    }
    if (frame.with_ref) {
        // The reference node is the parent of Hips (docs/protocol.md §2.5).
        glm::quat rr = axis_to_godot_rotation(euler_to_quat(frame.reference_euler(), skeleton.order));
        glm::vec3 rp = axis_to_godot_position(frame.reference_position());
        out.local_position[0] = rp + rr * out.local_position[0];
        out.local_rotation[0] = rr * out.local_rotation[0];
    }
    forward_kinematics(skeleton, out);
}

namespace {

// Column of the first channel, whether the joint has X/Y/Z position channels first, and the rotation
// order its rotation channels spell. False for any other layout.
bool joint_layout(const BvhJoint& j, bool& has_position, RotationOrder& order) {
    size_t r = 0;
    if (j.channels.size() == 6) {
        if (j.channels[0] != BvhChannel::Xposition || j.channels[1] != BvhChannel::Yposition ||
            j.channels[2] != BvhChannel::Zposition) {
            return false;
        }
        has_position = true;
        r = 3;
    } else if (j.channels.size() == 3) {
        has_position = false;
    } else {
        return false;
    }
    char letters[3];
    for (int k = 0; k < 3; ++k) {
        BvhChannel c = j.channels[r + size_t(k)];
        if (c < BvhChannel::Xrotation) {
            return false;
        }
        letters[k] = char('X' + (int(c) - int(BvhChannel::Xrotation)));
    }
    auto o = parse_rotation_order(std::string_view(letters, 3));
    if (!o) {
        return false;
    }
    order = *o;
    return true;
}

} // namespace

bool pose_from_bvh_row(const SourceSkeleton& skeleton, const BvhFile& file, int frame, SourcePose& out,
                       OffsetSource offsets) {
    if (frame < 0 || frame >= file.frame_count) {
        return false;
    }
    const float* row = file.frame(frame);
    std::array<bool, kBoneCount> seen{};
    int col = 0;
    for (const BvhJoint& j : file.joints) {
        int b = find_bone(skeleton.kind, j.name);
        bool has_pos = false;
        RotationOrder order = skeleton.order;
        if (b >= 0) {
            if (!joint_layout(j, has_pos, order) || (b == 0 && !has_pos)) {
                return false;
            }
            seen[size_t(b)] = true;
            int rot = col + (has_pos ? 3 : 0);
            out.local_rotation[size_t(b)] =
                axis_to_godot_rotation(euler_to_quat(glm::vec3(row[rot], row[rot + 1], row[rot + 2]), order));
            if (b == 0 || (offsets == OffsetSource::Stream && has_pos)) {
                out.local_position[size_t(b)] =
                    axis_to_godot_position(glm::vec3(row[col], row[col + 1], row[col + 2]));
            } else {
                out.local_position[size_t(b)] = skeleton.rest_offsets[size_t(b)];
            }
        }
        col += int(j.channels.size());
    }
    for (bool s : seen) {
        if (!s) {
            return false;
        }
    }
    forward_kinematics(skeleton, out);
    return true;
}

} // namespace axis
