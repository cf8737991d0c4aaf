// Reference poses that the retargeter measures motion against: the performer's (source) and the
// rig's (target). Plain data so that a Godot resource can store it (to_floats / from_floats).
#pragma once

#include "bone_transform.h"
#include "core/protocol/bone_table.h"

#include <array>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace axis {

struct Calibration {
    // Global rotations of the performer's reference pose (Godot space). Default: identity for
    // every bone, i.e. the Axis T-pose.
    std::array<glm::quat, kBoneCount> source_global;
    // The performer's Hips position in the reference pose, metres. Hips motion is measured from
    // here, so calibrating also sets the origin.
    glm::vec3 source_hips{0};
    // The rig's reference pose, local to each parent (default: the rests). Empty: not calibrated,
    // the retargeter's default reference (rest or automatic T-pose, Retargeter::default_reference).
    std::vector<BoneTransform> target_local;

    Calibration() { source_global.fill(glm::quat(1, 0, 0, 0)); }

    // Layout: [version=1, bone_count=59, 59 x (x,y,z,w), hips x,y,z, target_count,
    //          target_count x (qx,qy,qz,qw, px,py,pz, sx,sy,sz)].
    void to_floats(std::vector<float>& out) const;
    bool from_floats(const float* data, size_t count, std::string* error = nullptr);
};

} // namespace axis
