// Retargeting Axis mocap onto any skeleton: world-space deltas against a reference pose.
//
// Usage (what AxisMocapModifier3D does each frame; nothing here allocates after setup()):
//
//   // once, when the skeleton or the mapping changes
//   axis::SourceSkeleton source = axis::SourceSkeleton::standard(axis::SkeletonKind::AxisStudio);
//   axis::TargetSkeleton target;                       // from Skeleton3D: names, parents, get_bone_rest
//   for (...) target.add_bone(name, parent, rest);
//   axis::AutoMapResult map = axis::auto_map(source.kind, target);   // or fill a BoneMapping by hand
//   axis::Retargeter rt;
//   if (!rt.setup(source, target, map.mapping, &error)) { ... }
//   rt.set_settings(settings);                         // hips, root motion, mirror, masks
//   axis::SourcePose src;  axis::TargetPose out;  out.resize(target.size());
//
//   // every frame
//   axis::pose_from_frame(source, newest_frame, src);  // Euler -> quaternions -> FK, metres
//   rt.retarget(src, out);
//   for (int b = 0; b < target.size(); ++b) {          // local to parent, as Skeleton3D wants
//       skeleton->set_bone_pose_rotation(b, to_godot(out.local[b].rotation));
//       if (rt.drives_position(b)) skeleton->set_bone_pose_position(b, to_godot(out.local[b].position));
//   }
//
//   // "Calibrate" button: performer stands in the reference pose, the rig shows its reference pose
//   // (e.g. the user posed an A-pose rig into a T-pose): both become the reference.
//   rt.calibrate(src, current_target_pose);            // store rt.calibration().to_floats() in a resource
//
// The maths: for a target bone j driven by source bone i,
//   world_j = F * (S_i * S0_i^-1) * F^-1 * T0_j,   F = C * Y(facing_yaw)
// where S_i is the source's global rotation now, S0_i in the source reference pose, T0_j the
// target bone's global rotation in the target reference pose, C the rig frame (rig_frame.h: the
// character's left/up/forward in skeleton space) and Y(facing_yaw) a user yaw on top. The local
// rotation is then parent_world^-1 * world_j. Because only world-space deltas move between the
// skeletons, any rest orientation works (Mixamo, Blender axes, odd roll), unmapped source bones
// (Neck1, InHand*) fold into their mapped descendants automatically, and unmapped target bones keep
// their reference local transform while their mapped children still get the right world motion.
#pragma once

#include "bone_mapping.h"
#include "calibration.h"
#include "rig_frame.h"
#include "source_pose.h"
#include "source_skeleton.h"
#include "t_pose_reference.h"
#include "target_skeleton.h"

#include <cstdint>
#include <string>
#include <vector>

namespace axis {

enum class HipsTranslation {
    Off,    // Hips stay at the reference position (rotations only)
    On,     // source Hips motion, metres for metres
    Scaled, // source Hips motion * (target hips height / source hips height): the default
};

struct RetargetSettings {
    HipsTranslation hips_translation = HipsTranslation::Scaled;
    bool lock_horizontal = false; // drop the X/Z part of the Hips motion
    bool lock_vertical = false;   // drop the Y part
    float floor_offset = 0;       // metres added to the Hips height
    // A user factor on the Hips motion away from its reference, after hips_translation (and on
    // the root motion taken from it), e.g. to exaggerate or damp a performer's travel.
    float hips_motion_scale = 1;
    // Put the horizontal Hips motion and the facing yaw on the root bone (set_root_bone; by default
    // a bone named "Root" above Hips). Hips keep the same world transform.
    bool root_motion = false;
    bool mirror = false;             // swap left and right
    uint32_t enabled_groups = 0x7ff; // BoneGroup bits (kGroupAll): disabled bones are not driven
    // A yaw about the character's up on top of the rig frame: 0 keeps the detected facing, 180 turns
    // the motion around (for a rig the detection gets backwards).
    float target_facing_yaw_degrees = 0;
    // How the character's frame is found (rig_frame.h); Auto works for Blender armatures, rigs
    // facing -Z or +-X and scaled armatures.
    RigFrameMode rig_frame = RigFrameMode::Auto;
    // The rig's reference pose when no calibration gives one (t_pose_reference.h): by default the
    // automatic T-pose for a rig whose rest is not a T-pose, else the rest.
    ReferencePose reference = ReferencePose::Auto;
};

// What retarget() does with the target bones it does not drive (unmapped, disabled by a mask).
enum class UndrivenBones {
    Reference, // set them to the reference pose (calibration or rest)
    Given,     // keep out.local as the caller filled it (the rig's current pose, e.g. from an
               // AnimationPlayer); mapped children still get the right world rotation
};

class Retargeter {
  public:
    // Allocates and precomputes; retarget() then never allocates. Resets the calibration to the
    // default (source T-pose == target rest).
    bool setup(const SourceSkeleton& source, const TargetSkeleton& target, const BoneMapping& mapping,
               std::string* error = nullptr);
    // Also redetects the rig frame (allocates: call it at setup, not every frame).
    void set_settings(const RetargetSettings& settings);
    const RetargetSettings& settings() const { return settings_; }

    // The bone that root motion goes to, or -1. setup() picks an ancestor of the mapped Hips named
    // "Root" (any case) when there is one.
    void set_root_bone(int target_bone) { root_bone_ = target_bone; }
    int root_bone() const { return root_bone_; }

    // Back to the default reference: the performer's Axis T-pose, and the rig's rest or automatic
    // T-pose as settings().reference says.
    void reset_calibration();
    // Current performer pose and current rig pose become the reference.
    void calibrate(const SourcePose& source, const TargetPose& target);
    // The "Calibrate" button: the performer's pose becomes its reference, and the rig's current
    // pose the rig's, unless the rig shows its rest (nobody posed it): then the rig keeps its
    // default reference (the automatic T-pose of an A-pose rig), so calibrating works on top of it.
    void calibrate_performer(const SourcePose& source, const TargetPose& rig_now);
    // Only the rig's reference (e.g. an A-pose rig posed into a T-pose); the performer's reference
    // stays as it is (by default the Axis T-pose).
    void calibrate_target(const TargetPose& target);
    // With `with_target` false only the performer's part is taken; the rig's reference stays the
    // default (the reference option overriding a stored calibration's rig pose).
    bool set_calibration(const Calibration& calibration, std::string* error = nullptr,
                         bool with_target = true);
    const Calibration& calibration() const { return calibration_; }
    // Whether the rig's part of calibration() was calibrated (else it is the default reference; a
    // stored calibration then leaves target_local empty, so the default follows the rig).
    bool has_calibrated_target() const { return calibrated_target_; }
    // The rig's reference when no calibration gives one (rest or automatic T-pose), and what the
    // rest was measured to be.
    const std::vector<BoneTransform>& default_reference() const;
    const TPoseReference& t_pose_reference() const { return t_pose_; }
    // True when the reference in use is the automatic T-pose (not a calibrated or rest pose).
    bool uses_automatic_t_pose() const { return !calibrated_target_ && automatic_default(); }
    // For people: "automatic T-pose (rest is an A-pose, arms 56° down)", "rest (a T-pose)",
    // "calibrated".
    std::string reference_description() const;

    // The skeleton's transform in its model root (for Godot: the Node3D chain from the Skeleton3D
    // up to the model's root). Its rotation and scale enter the rig frame. Allocates.
    void set_model_transform(const BoneTransform& skeleton_to_model);
    const BoneTransform& model_transform() const { return model_transform_; }
    // The character's frame in skeleton space, detected at setup / set_settings / set_model_transform.
    const RigFrame& rig_frame() const { return rig_frame_; }

    // Hips height ratio used by HipsTranslation::Scaled (target reference / source reference, the
    // target's height measured along the rig's up in model units).
    float hips_scale() const { return hips_scale_ * rig_frame_.metres_per_unit; }

    // Writes out.local and out.global for every target bone (out must have target.size() bones).
    // With UndrivenBones::Given, out.local of the bones it does not drive is read, not written.
    void retarget(const SourcePose& source, TargetPose& out,
                  UndrivenBones undriven = UndrivenBones::Reference) const;

    // True for bones whose rotation retarget() drives: mapped and enabled, and the root bone with
    // root motion. The others are what UndrivenBones says.
    bool drives_rotation(int target_bone) const;
    // True for bones whose position retarget() changes (the mapped Hips and the root bone); the others
    // keep their reference position, which the caller may skip setting.
    bool drives_position(int target_bone) const;
    int target_hips() const { return hips_target_; }

    // What retarget(..., UndrivenBones::Given) reads of out.local, per target bone (refreshed by
    // setup and set_settings). A caller that fills out.local from a live rig each frame reads only
    // these parts: a driven rotation depends on its ancestors' rotations, and a driven position
    // (Hips, root) on its ancestors' whole transforms; nothing else reaches what retarget() drives.
    // Bones marked kGivenNothing may hold anything (their out.global is then meaningless).
    enum GivenRead : uint8_t {
        kGivenNothing = 0,
        kGivenRotation = 1,
        kGivenPositionScale = 2,
        kGivenTransform = kGivenRotation | kGivenPositionScale,
    };
    const std::vector<uint8_t>& given_reads() const { return given_reads_; }
    // Whether retarget(..., undriven) reads anything of out.local: when not, its result depends on
    // the source pose alone, and may be computed away from the live rig (live/rig_table.h).
    bool reads_given(UndrivenBones undriven) const;
    int bone_count() const { return target_.size(); }

  private:
    void refresh_reference();
    void refresh_frame();
    void refresh_given_reads();
    bool automatic_default() const;

    SourceSkeleton source_;
    TargetSkeleton target_;
    BoneMapping mapping_;
    RetargetSettings settings_;
    Calibration calibration_;
    bool calibrated_target_ = false; // calibration_.target_local came from calibrate / set_calibration
    TPoseReference t_pose_;          // recomputed with the rig frame
    std::vector<int> order_;
    std::vector<int> driver_;          // source bone per target bone, -1
    std::vector<uint8_t> given_reads_; // GivenRead per target bone
    TargetPose reference_;             // FK of calibration_.target_local
    TargetPose rest_;                  // FK of the target's rests: the rig frame's landmarks
    BoneTransform model_transform_;
    RigFrame rig_frame_;
    std::array<glm::quat, kBoneCount> source_reference_inverse_;
    // Per target bone j driven by source bone s: S0_s^-1 * F^-1 * T0_j, so that without mirroring
    // world_j = F * S_s * driven_reference_[j] (two products a bone a frame instead of four).
    std::vector<glm::quat> driven_reference_;
    glm::quat facing_{1, 0, 0, 0}; // F: the rig frame with the user's yaw on top
    int root_bone_ = -1;
    int hips_target_ = -1;
    float hips_scale_ = 1; // skeleton units of hips motion per metre of performer hips motion
    std::array<int, kBoneCount> mirror_{};
};

} // namespace axis
