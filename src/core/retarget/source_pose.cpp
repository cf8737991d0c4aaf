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
            if (!parse_axis_joint_channels(j.channels, has_pos, order) || (b == 0 && !has_pos)) {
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
