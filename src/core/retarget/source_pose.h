// One pose of the source skeleton in Godot space (metres, quaternions): local rotations and
// offsets from a decoded frame, and their forward kinematics.
#pragma once

#include "core/protocol/bvh_frame.h"
#include "source_skeleton.h"

#include <array>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace axis {

struct SourcePose {
    std::array<glm::quat, kBoneCount> local_rotation;
    std::array<glm::vec3, kBoneCount> local_position; // metres; Hips: its position in the world
    std::array<glm::quat, kBoneCount> global_rotation;
    std::array<glm::vec3, kBoneCount> global_position; // metres

    SourcePose();
    // The skeleton's rest (its T-pose): identity rotations, rest offsets.
    static SourcePose rest(const SourceSkeleton& skeleton);
};

enum class OffsetSource {
    Stream,   // joint offsets from the frame when it carries displacement, else the skeleton's
    Skeleton, // always the skeleton's offsets (the frame only drives rotations and hips position)
};

// Locals from a frame: rotations from the Euler channels in skeleton.order, Hips position from the
// frame, other offsets per `offsets`. When the frame has a reference node, it becomes the parent of
// Hips. Then runs forward_kinematics. Never allocates.
void pose_from_frame(const SourceSkeleton& skeleton, const BvhFrame& frame, SourcePose& out,
                     OffsetSource offsets = OffsetSource::Stream);

// Same, from one row of a BVH file whose joints are in bone-table order with 6 channels
// (Xposition Yposition Zposition then the three rotations in skeleton.order), or 3 rotation channels
// for non-root joints. Returns false if the file's channel layout is not one of those.
bool pose_from_bvh_row(const SourceSkeleton& skeleton, const BvhFile& file, int frame, SourcePose& out,
                       OffsetSource offsets = OffsetSource::Stream);

// global_* from local_* (joints are ordered parents first).
void forward_kinematics(const SourceSkeleton& skeleton, SourcePose& pose);

} // namespace axis
