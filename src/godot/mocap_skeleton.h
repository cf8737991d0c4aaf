// MocapSkeleton: a Resource with everything needed to drive one rig from Axis data: the bone map
// (Axis bone name -> target bone name), the retarget options and the calibration.
#pragma once

#include "assign_changed.h"
#include "core/retarget/bone_mapping.h"
#include "core/retarget/interpolation_buffer.h"
#include "core/retarget/mapping_validation.h"
#include "core/retarget/retargeter.h"
#include "mocap_enums.h"

#include <algorithm>
#include <godot_cpp/classes/resource.hpp>
#include <godot_cpp/classes/skeleton3d.hpp>
#include <godot_cpp/variant/dictionary.hpp>
#include <godot_cpp/variant/packed_float32_array.hpp>
#include <godot_cpp/variant/packed_string_array.hpp>

namespace godot {

class AxisMocapReceiver;

class MocapSkeleton : public Resource {
    GDCLASS(MocapSkeleton, Resource)

  public:
    enum HipsMode { HIPS_OFF, HIPS_ON, HIPS_SCALED };
    // Order as axis::RigFrameMode.
    enum RigFrame { RIG_FRAME_AUTO, RIG_FRAME_REST_POSE, RIG_FRAME_MODEL_ROOT, RIG_FRAME_SKELETON };
    // The rig's reference pose (what the performer's reference maps to). Auto: the calibration's
    // rig pose when there is one, else the automatic T-pose when the rest is not a T-pose, else the
    // rest. Rest / Automatic override the calibration's rig pose (its performer pose still counts).
    enum ReferencePose { REFERENCE_AUTO, REFERENCE_REST, REFERENCE_AUTOMATIC_T_POSE, REFERENCE_CALIBRATED };
    // The Skeleton3D metadata where an importer leaves the humanoid table a file carries
    // (addons/axis_mocap/editor: VRM humanBones, the import dock's BoneMap):
    // {"origin": String, "bones": {role or SkeletonProfileHumanoid name: bone name}}.
    static constexpr const char* kHumanoidMeta = "axis_mocap_humanoid";

    void set_source_skeleton(mocap_enums::AxisMocapReceiver::SkeletonKind p_kind) {
        set_setting(source_skeleton, p_kind);
    }
    mocap_enums::AxisMocapReceiver::SkeletonKind get_source_skeleton() const { return source_skeleton; }
    void set_bone_map(const Dictionary& p_map);
    Dictionary get_bone_map() const { return bone_map; }
    void set_hips_mode(HipsMode p_mode) { set_setting(hips_mode, p_mode); }
    HipsMode get_hips_mode() const { return hips_mode; }
    void set_hips_scale(double p_scale) { set_setting(hips_scale, std::max(0.0, p_scale)); }
    double get_hips_scale() const { return hips_scale; }
    void set_lock_horizontal(bool p_lock) { set_setting(lock_horizontal, p_lock); }
    bool get_lock_horizontal() const { return lock_horizontal; }
    void set_lock_vertical(bool p_lock) { set_setting(lock_vertical, p_lock); }
    bool get_lock_vertical() const { return lock_vertical; }
    void set_floor_offset(double p_offset) { set_setting(floor_offset, p_offset); }
    double get_floor_offset() const { return floor_offset; }
    void set_facing_yaw(double p_degrees) { set_setting(facing_yaw, p_degrees); }
    double get_facing_yaw() const { return facing_yaw; }
    void set_rig_frame(RigFrame p_frame) { set_setting(rig_frame, p_frame); }
    RigFrame get_rig_frame() const { return rig_frame; }
    void set_reference_pose(ReferencePose p_pose) { set_setting(reference_pose, p_pose); }
    ReferencePose get_reference_pose() const { return reference_pose; }
    void set_root_motion(bool p_enabled) { set_setting(root_motion, p_enabled); }
    bool get_root_motion() const { return root_motion; }
    void set_mirror(bool p_enabled) { set_setting(mirror, p_enabled); }
    bool get_mirror() const { return mirror; }
    void set_enable_body(bool p_enabled) { set_setting(enable_body, p_enabled); }
    bool get_enable_body() const { return enable_body; }
    void set_enable_left_hand(bool p_enabled) { set_setting(enable_left_hand, p_enabled); }
    bool get_enable_left_hand() const { return enable_left_hand; }
    void set_enable_right_hand(bool p_enabled) { set_setting(enable_right_hand, p_enabled); }
    bool get_enable_right_hand() const { return enable_right_hand; }
    void set_filter_enabled(bool p_enabled) { set_setting(filter_enabled, p_enabled); }
    bool get_filter_enabled() const { return filter_enabled; }
    void set_filter_min_cutoff(double p_hz) { set_setting(filter_min_cutoff, std::max(0.001, p_hz)); }
    double get_filter_min_cutoff() const { return filter_min_cutoff; }
    void set_filter_beta(double p_beta) { set_setting(filter_beta, std::max(0.0, p_beta)); }
    double get_filter_beta() const { return filter_beta; }
    void set_interpolation_delay(double p_seconds) {
        set_setting(interpolation_delay,
                    std::clamp(p_seconds, 0.0, axis::InterpolationBuffer::kMaxDelaySeconds));
    }
    double get_interpolation_delay() const { return interpolation_delay; }
    void set_calibration(const PackedFloat32Array& p_data) { set_setting(calibration, p_data); }
    PackedFloat32Array get_calibration() const { return calibration; }

    Dictionary auto_map(Skeleton3D* p_skeleton, int p_preset = 0);
    void clear_mapping();
    void set_target_bone(const String& p_axis_bone, const String& p_target_bone);
    String get_target_bone(const String& p_axis_bone) const;
    // Problems of the map for a stream of p_skeleton_kind (-1: the kind the map was made for).
    PackedStringArray validate(Skeleton3D* p_skeleton, int p_skeleton_kind = -1) const;
    bool calibrate(AxisMocapReceiver* p_receiver, int p_avatar, Skeleton3D* p_skeleton);
    bool calibrate_reference_pose(Skeleton3D* p_skeleton);
    void clear_calibration();
    bool is_calibrated() const { return !calibration.is_empty(); }

    static PackedStringArray get_axis_bone_names(mocap_enums::AxisMocapReceiver::SkeletonKind p_kind);
    static PackedStringArray get_body_bone_names(mocap_enums::AxisMocapReceiver::SkeletonKind p_kind);
    static PackedStringArray get_hand_bone_names(bool p_left,
                                                 mocap_enums::AxisMocapReceiver::SkeletonKind p_kind);
    static PackedStringArray get_preset_names();

    // For the modifier (not bound). Bumps on every change, so users can rebuild lazily.
    uint64_t get_revision() const { return revision; }
    axis::SkeletonKind core_kind() const;
    // The map's keys read as bone names of p_kind (the streaming receiver's skeleton kind).
    axis::BoneMapping build_mapping(const axis::TargetSkeleton& p_target, axis::SkeletonKind p_kind) const;
    axis::RetargetSettings build_settings() const;
    // setup() + settings + stored calibration. False with a message when the mapping is unusable.
    bool configure(axis::Retargeter& r_retargeter, const axis::SourceSkeleton& p_source,
                   const axis::TargetSkeleton& p_target, String* r_error = nullptr) const;

  protected:
    static void _bind_methods();

  private:
    void changed();
    // The setters of the settings: the revision bumps and `changed` is emitted only on a change.
    template <typename V> void set_setting(V& r_setting, const V& p_value) {
        if (axis_godot::assign_changed(r_setting, p_value)) {
            changed();
        }
    }
    std::vector<axis::MappingEntry> mapping_entries() const;
    // p_rig_pose_is_reference: "Rig pose as reference" (the rig's pose, whatever it is); else
    // Calibrate, which keeps the default reference of a rig left at its rest.
    bool store_calibration(const axis::SourceSkeleton& p_source, const axis::SourcePose& p_source_pose,
                           Skeleton3D* p_skeleton, const char* p_caller, bool p_rig_pose_is_reference);

    mocap_enums::AxisMocapReceiver::SkeletonKind source_skeleton =
        mocap_enums::AxisMocapReceiver::SKELETON_AXIS_STUDIO;
    Dictionary bone_map;
    HipsMode hips_mode = HIPS_SCALED;
    double hips_scale = 1.0;
    bool lock_horizontal = false;
    bool lock_vertical = false;
    double floor_offset = 0.0;
    double facing_yaw = 0.0;
    RigFrame rig_frame = RIG_FRAME_AUTO;
    ReferencePose reference_pose = REFERENCE_AUTO;
    bool root_motion = false;
    bool mirror = false;
    bool enable_body = true;
    bool enable_left_hand = true;
    bool enable_right_hand = true;
    bool filter_enabled = false;
    double filter_min_cutoff = 1.0;
    double filter_beta = 0.0;
    double interpolation_delay = 0.0;
    PackedFloat32Array calibration;
    uint64_t revision = 1;
};

} // namespace godot

VARIANT_ENUM_CAST(MocapSkeleton::HipsMode);
VARIANT_ENUM_CAST(MocapSkeleton::RigFrame);
VARIANT_ENUM_CAST(MocapSkeleton::ReferencePose);
