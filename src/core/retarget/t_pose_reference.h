// The automatic T-pose reference: the pose of a rig that the performer's T-pose maps to, computed
// from the rig itself when its rest is not a T-pose (an A-pose, arms hanging).
//
// The retargeter measures motion against a reference pose of the rig (Calibration::target_local);
// by default that is the rest. On an A-pose rig the performer's T-pose then shows the arms 45-60
// degrees below where they belong. This computes a T-pose from the rest instead: each corrected
// bone's rest is turned by the shortest rotation (a swing, so its roll about its own axis stays)
// that takes its direction, from its joint to the next mapped joint down the chain, to the
// direction the same Axis bones have in the Axis T-pose (the source skeleton's rest offsets): arms
// and hands straight out to the character's left and right, legs straight down, the spine and
// neck up, fingers straight along the hand and the thumb as Axis holds it. Hips, shoulders, feet
// and the head keep their rest. Parents are corrected first; a child inherits its parent's turn
// before its own swing is measured.
//
// The result is a list of local transforms for Calibration::target_local: the one reference
// mechanism that calibration and "Rig pose as reference" also fill.
#pragma once

#include "bone_mapping.h"
#include "bone_transform.h"
#include "rig_frame.h"
#include "source_skeleton.h"
#include "target_skeleton.h"

#include <string>
#include <vector>

namespace axis {

// Which reference pose of the rig the performer's reference pose maps to.
enum class ReferencePose {
    Auto,      // the automatic T-pose when the rest is not a T-pose, else the rest (default)
    Rest,      // the rest as it is
    Automatic, // the automatic T-pose, whatever the rest
};

// Upper arms further than this from the T-pose direction (mean of both) make a rest "not a T-pose".
constexpr float kTPoseToleranceDegrees = 15;

struct TPoseReference {
    std::vector<BoneTransform> local; // the automatic T-pose, local to each parent
    bool measured = false;            // both upper arms and their forearms are mapped
    bool rest_is_t_pose = true;       // also true when not measured (nothing to correct by)
    float arms_off_degrees = 0;       // mean angle of the upper arms from the T-pose direction
    float arms_down_degrees = 0;      // mean angle of the upper arms below the horizontal
    int corrected_bones = 0;          // bones whose direction the automatic T-pose changed (> 0.01 deg)
    // For people: "a T-pose", "an A-pose, arms 56° down", "arms down 79°", "not measured: ...".
    std::string rest_shape;
};

// `rest` is the FK of target.rests (global, skeleton space); `frame` the rig frame detected on it;
// `order` target.processing_order().
TPoseReference automatic_t_pose(const SourceSkeleton& source, const TargetSkeleton& target,
                                const std::vector<int>& order, const TargetPose& rest,
                                const BoneMapping& mapping, const RigFrame& frame);

} // namespace axis
