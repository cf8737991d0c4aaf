#include "mocap_skeleton.h"

#include "core/protocol/bone_table.h"
#include "core/retarget/auto_map.h"
#include "core/retarget/bone_mask.h"
#include "core/retarget/calibration.h"
#include "core/retarget/mapping_validation.h"
#include "godot_conversions.h"

#include <algorithm>
#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/variant/utility_functions.hpp>
#include <string>
#include <vector>

using namespace godot;
using axis_godot::to_godot;
using axis_godot::to_std;

namespace {

PackedStringArray to_godot_names(const std::vector<std::string_view>& names) {
    PackedStringArray out;
    for (std::string_view name : names) {
        out.push_back(to_godot(name));
    }
    return out;
}

axis::SkeletonKind kind_of(AxisMocapReceiver::SkeletonKind kind) {
    return kind == AxisMocapReceiver::SKELETON_AXIS_NEURON ? axis::SkeletonKind::AxisNeuron
                                                           : axis::SkeletonKind::AxisStudio;
}

} // namespace

void MocapSkeleton::changed() {
    ++revision;
    emit_changed();
}

axis::SkeletonKind MocapSkeleton::core_kind() const {
    return kind_of(source_skeleton);
}

void MocapSkeleton::set_source_skeleton(AxisMocapReceiver::SkeletonKind p_kind) {
    source_skeleton = p_kind;
    changed();
}

void MocapSkeleton::set_bone_map(const Dictionary& p_map) {
    bone_map = p_map.duplicate();
    changed();
}

void MocapSkeleton::set_hips_mode(HipsMode p_mode) {
    hips_mode = p_mode;
    changed();
}

void MocapSkeleton::set_hips_scale(double p_scale) {
    hips_scale = p_scale;
    changed();
}

void MocapSkeleton::set_lock_horizontal(bool p_lock) {
    lock_horizontal = p_lock;
    changed();
}

void MocapSkeleton::set_lock_vertical(bool p_lock) {
    lock_vertical = p_lock;
    changed();
}

void MocapSkeleton::set_floor_offset(double p_offset) {
    floor_offset = p_offset;
    changed();
}

void MocapSkeleton::set_facing_yaw(double p_degrees) {
    facing_yaw = p_degrees;
    changed();
}

static_assert(int(axis::RigFrameMode::Auto) == MocapSkeleton::RIG_FRAME_AUTO &&
                  int(axis::RigFrameMode::RestPose) == MocapSkeleton::RIG_FRAME_REST_POSE &&
                  int(axis::RigFrameMode::ModelRoot) == MocapSkeleton::RIG_FRAME_MODEL_ROOT &&
                  int(axis::RigFrameMode::Skeleton) == MocapSkeleton::RIG_FRAME_SKELETON,
              "MocapSkeleton::RigFrame follows axis::RigFrameMode");

void MocapSkeleton::set_rig_frame(RigFrame p_frame) {
    rig_frame = p_frame;
    changed();
}

void MocapSkeleton::set_root_motion(bool p_enabled) {
    root_motion = p_enabled;
    changed();
}

void MocapSkeleton::set_mirror(bool p_enabled) {
    mirror = p_enabled;
    changed();
}

void MocapSkeleton::set_enable_body(bool p_enabled) {
    enable_body = p_enabled;
    changed();
}

void MocapSkeleton::set_enable_left_hand(bool p_enabled) {
    enable_left_hand = p_enabled;
    changed();
}

void MocapSkeleton::set_enable_right_hand(bool p_enabled) {
    enable_right_hand = p_enabled;
    changed();
}

void MocapSkeleton::set_filter_enabled(bool p_enabled) {
    filter_enabled = p_enabled;
    changed();
}

void MocapSkeleton::set_filter_min_cutoff(double p_hz) {
    filter_min_cutoff = std::max(0.001, p_hz);
    changed();
}

void MocapSkeleton::set_filter_beta(double p_beta) {
    filter_beta = std::max(0.0, p_beta);
    changed();
}

void MocapSkeleton::set_interpolation_delay(double p_seconds) {
    interpolation_delay = std::max(0.0, p_seconds);
    changed();
}

void MocapSkeleton::set_calibration(const PackedFloat32Array& p_data) {
    calibration = p_data;
    changed();
}

axis::BoneMapping MocapSkeleton::build_mapping(const axis::TargetSkeleton& p_target,
                                               axis::SkeletonKind p_kind) const {
    axis::BoneMapping mapping;
    const Array keys = bone_map.keys();
    for (int64_t i = 0; i < keys.size(); ++i) {
        const String axis_name = keys[i];
        const String target_name = bone_map[keys[i]];
        const int source = axis::find_bone(p_kind, to_std(axis_name));
        if (source >= 0 && !target_name.is_empty()) {
            mapping.set(source, to_std(target_name), p_target);
        }
    }
    return mapping;
}

axis::RetargetSettings MocapSkeleton::build_settings() const {
    axis::RetargetSettings settings;
    settings.hips_translation = hips_mode == HIPS_OFF  ? axis::HipsTranslation::Off
                                : hips_mode == HIPS_ON ? axis::HipsTranslation::On
                                                       : axis::HipsTranslation::Scaled;
    settings.lock_horizontal = lock_horizontal;
    settings.lock_vertical = lock_vertical;
    settings.floor_offset = float(floor_offset);
    settings.hips_motion_scale = float(hips_scale);
    settings.root_motion = root_motion;
    settings.mirror = mirror;
    settings.target_facing_yaw_degrees = float(facing_yaw);
    settings.rig_frame = axis::RigFrameMode(int(rig_frame));
    uint32_t groups = 0;
    groups |= enable_body ? uint32_t(axis::kGroupBody) : 0u;
    groups |= enable_left_hand ? uint32_t(axis::kGroupLeftHand) : 0u;
    groups |= enable_right_hand ? uint32_t(axis::kGroupRightHand) : 0u;
    settings.enabled_groups = groups;
    return settings;
}

bool MocapSkeleton::configure(axis::Retargeter& r_retargeter, const axis::SourceSkeleton& p_source,
                              const axis::TargetSkeleton& p_target, String* r_error) const {
    std::string error;
    // The receiver's skeleton kind decides which names the map's keys mean.
    const axis::BoneMapping mapping = build_mapping(p_target, p_source.kind);
    if (!r_retargeter.setup(p_source, p_target, mapping, &error)) {
        if (r_error) {
            *r_error = to_godot(error);
        }
        return false;
    }
    if (r_error) {
        *r_error = to_godot(axis::skeleton_kind_mismatch(core_kind(), p_source.kind));
    }
    r_retargeter.set_settings(build_settings());
    if (!calibration.is_empty()) {
        axis::Calibration stored;
        if (!stored.from_floats(calibration.ptr(), size_t(calibration.size()), &error) ||
            !r_retargeter.set_calibration(stored, &error)) {
            if (r_error) {
                *r_error = "calibration ignored: " + to_godot(error);
            }
            r_retargeter.reset_calibration();
        }
    }
    return true;
}

Dictionary MocapSkeleton::auto_map(Skeleton3D* p_skeleton, int p_preset) {
    Dictionary result;
    ERR_FAIL_NULL_V(p_skeleton, result);
    const axis::TargetSkeleton target = axis_godot::target_from_skeleton(*p_skeleton);
    const axis::AutoMapResult mapped = axis::auto_map(core_kind(), target);
    const axis::BoneTable& table = axis::bone_table(core_kind());

    Dictionary map;
    Dictionary scores;
    PackedStringArray unmapped_axis, unmapped_target;
    for (int s = 0; s < axis::kBoneCount; ++s) {
        const String axis_name = to_godot(table.names[size_t(s)]);
        const int t = mapped.mapping.target[size_t(s)];
        if (t >= 0) {
            map[axis_name] = to_godot(target.names[size_t(t)]);
        }
        scores[axis_name] = mapped.score[size_t(s)];
    }
    for (int s : mapped.unmapped_source) {
        unmapped_axis.push_back(to_godot(table.names[size_t(s)]));
    }
    for (int t : mapped.unmapped_target) {
        unmapped_target.push_back(to_godot(target.names[size_t(t)]));
    }
    bone_map = map;
    changed();

    result["mapped"] = int64_t(mapped.mapping.mapped_count());
    result["unmapped_axis"] = unmapped_axis;
    result["unmapped_target"] = unmapped_target;
    result["scores"] = scores;
    return result;
}

void MocapSkeleton::clear_mapping() {
    // A new Dictionary rather than clear(): a copy someone took with get_bone_map() (an undo
    // snapshot, say) shares storage with ours and must keep its contents.
    bone_map = Dictionary();
    changed();
}

void MocapSkeleton::set_target_bone(const String& p_axis_bone, const String& p_target_bone) {
    ERR_FAIL_COND_MSG(axis::find_bone(core_kind(), to_std(p_axis_bone)) < 0,
                      "Not a bone of the source skeleton: " + p_axis_bone);
    bone_map = bone_map.duplicate(); // copy on write, as in clear_mapping()
    if (p_target_bone.is_empty()) {
        bone_map.erase(p_axis_bone);
    } else {
        bone_map[p_axis_bone] = p_target_bone;
    }
    changed();
}

String MocapSkeleton::get_target_bone(const String& p_axis_bone) const {
    return bone_map.get(p_axis_bone, String());
}

std::vector<axis::MappingEntry> MocapSkeleton::mapping_entries() const {
    std::vector<axis::MappingEntry> entries;
    const Array keys = bone_map.keys();
    for (int64_t i = 0; i < keys.size(); ++i) {
        entries.push_back({to_std(String(keys[i])), to_std(String(bone_map[keys[i]]))});
    }
    return entries;
}

PackedStringArray MocapSkeleton::validate(Skeleton3D* p_skeleton, int p_skeleton_kind) const {
    const axis::SkeletonKind kind =
        p_skeleton_kind < 0 ? core_kind() : kind_of(AxisMocapReceiver::SkeletonKind(p_skeleton_kind));
    PackedStringArray problems;
    const std::string mismatch = axis::skeleton_kind_mismatch(core_kind(), kind);
    if (!mismatch.empty()) {
        problems.push_back(to_godot(mismatch));
    }
    std::vector<std::string> found;
    if (p_skeleton == nullptr) {
        found = axis::validate_mapping(kind, mapping_entries());
    } else {
        const axis::TargetSkeleton target = axis_godot::target_from_skeleton(*p_skeleton);
        found =
            axis::validate_mapping(kind, mapping_entries(), &target, to_std(String(p_skeleton->get_name())));
    }
    for (const std::string& problem : found) {
        problems.push_back(to_godot(problem));
    }
    return problems;
}

bool MocapSkeleton::store_calibration(const axis::SourceSkeleton& p_source,
                                      const axis::SourcePose& p_source_pose, Skeleton3D* p_skeleton,
                                      const char* p_caller) {
    const axis::TargetSkeleton target = axis_godot::target_from_skeleton(*p_skeleton);
    axis::Retargeter retargeter;
    String error;
    // The reference is measured without a previous calibration.
    const PackedFloat32Array previous = calibration;
    calibration.clear();
    const bool ok = configure(retargeter, p_source, target, &error);
    calibration = previous;
    if (!ok) {
        UtilityFunctions::push_warning("MocapSkeleton.", p_caller, ": ", error);
        return false;
    }
    axis::TargetPose rig_pose;
    axis_godot::pose_from_skeleton(*p_skeleton, rig_pose);
    retargeter.calibrate(p_source_pose, rig_pose);
    std::vector<float> floats;
    retargeter.calibration().to_floats(floats);
    PackedFloat32Array data;
    data.resize(int64_t(floats.size()));
    std::copy(floats.begin(), floats.end(), data.ptrw());
    set_calibration(data);
    return true;
}

bool MocapSkeleton::calibrate(AxisMocapReceiver* p_receiver, int p_avatar, Skeleton3D* p_skeleton) {
    ERR_FAIL_NULL_V(p_receiver, false);
    ERR_FAIL_NULL_V(p_skeleton, false);
    const axis::SourcePose* source_pose = p_receiver->shared_pose(p_avatar);
    if (source_pose == nullptr) {
        UtilityFunctions::push_warning("MocapSkeleton.calibrate: no frame from avatar ", p_avatar, " yet.");
        return false;
    }
    return store_calibration(p_receiver->source_skeleton(), *source_pose, p_skeleton, "calibrate");
}

bool MocapSkeleton::calibrate_reference_pose(Skeleton3D* p_skeleton) {
    ERR_FAIL_NULL_V(p_skeleton, false);
    const axis::SourceSkeleton source = axis::SourceSkeleton::standard(core_kind());
    return store_calibration(source, axis::SourcePose::rest(source), p_skeleton, "calibrate_reference_pose");
}

void MocapSkeleton::clear_calibration() {
    calibration.clear();
    changed();
}

PackedStringArray MocapSkeleton::get_axis_bone_names(AxisMocapReceiver::SkeletonKind p_kind) {
    return to_godot_names(axis::axis_bone_names(kind_of(p_kind), axis::kGroupAll));
}

PackedStringArray MocapSkeleton::get_body_bone_names(AxisMocapReceiver::SkeletonKind p_kind) {
    return to_godot_names(axis::axis_bone_names(kind_of(p_kind), axis::kGroupBody));
}

PackedStringArray MocapSkeleton::get_hand_bone_names(bool p_left, AxisMocapReceiver::SkeletonKind p_kind) {
    return to_godot_names(
        axis::axis_bone_names(kind_of(p_kind), p_left ? axis::kGroupLeftHand : axis::kGroupRightHand));
}

PackedStringArray MocapSkeleton::get_preset_names() {
    PackedStringArray names;
    // One matcher recognises every supported naming convention, so there is nothing to choose yet.
    names.push_back("Auto-detect");
    return names;
}

void MocapSkeleton::_bind_methods() {
#define AXIS_BIND_PROPERTY(m_name, m_setter, m_getter, m_arg)                                                \
    ClassDB::bind_method(D_METHOD(#m_setter, m_arg), &MocapSkeleton::m_setter);                              \
    ClassDB::bind_method(D_METHOD(#m_getter), &MocapSkeleton::m_getter);
    AXIS_BIND_PROPERTY(source_skeleton, set_source_skeleton, get_source_skeleton, "kind")
    AXIS_BIND_PROPERTY(bone_map, set_bone_map, get_bone_map, "map")
    AXIS_BIND_PROPERTY(hips_mode, set_hips_mode, get_hips_mode, "mode")
    AXIS_BIND_PROPERTY(hips_scale, set_hips_scale, get_hips_scale, "scale")
    AXIS_BIND_PROPERTY(lock_horizontal, set_lock_horizontal, get_lock_horizontal, "enabled")
    AXIS_BIND_PROPERTY(lock_vertical, set_lock_vertical, get_lock_vertical, "enabled")
    AXIS_BIND_PROPERTY(floor_offset, set_floor_offset, get_floor_offset, "metres")
    AXIS_BIND_PROPERTY(facing_yaw, set_facing_yaw, get_facing_yaw, "degrees")
    AXIS_BIND_PROPERTY(rig_frame, set_rig_frame, get_rig_frame, "frame")
    AXIS_BIND_PROPERTY(root_motion, set_root_motion, get_root_motion, "enabled")
    AXIS_BIND_PROPERTY(mirror, set_mirror, get_mirror, "enabled")
    AXIS_BIND_PROPERTY(enable_body, set_enable_body, get_enable_body, "enabled")
    AXIS_BIND_PROPERTY(enable_left_hand, set_enable_left_hand, get_enable_left_hand, "enabled")
    AXIS_BIND_PROPERTY(enable_right_hand, set_enable_right_hand, get_enable_right_hand, "enabled")
    AXIS_BIND_PROPERTY(filter_enabled, set_filter_enabled, get_filter_enabled, "enabled")
    AXIS_BIND_PROPERTY(filter_min_cutoff, set_filter_min_cutoff, get_filter_min_cutoff, "hz")
    AXIS_BIND_PROPERTY(filter_beta, set_filter_beta, get_filter_beta, "beta")
    AXIS_BIND_PROPERTY(interpolation_delay, set_interpolation_delay, get_interpolation_delay, "seconds")
    AXIS_BIND_PROPERTY(calibration, set_calibration, get_calibration, "data")
#undef AXIS_BIND_PROPERTY

    ClassDB::bind_method(D_METHOD("auto_map", "skeleton", "preset"), &MocapSkeleton::auto_map, DEFVAL(0));
    ClassDB::bind_method(D_METHOD("clear_mapping"), &MocapSkeleton::clear_mapping);
    ClassDB::bind_method(D_METHOD("set_target_bone", "axis_bone", "target_bone"),
                         &MocapSkeleton::set_target_bone);
    ClassDB::bind_method(D_METHOD("get_target_bone", "axis_bone"), &MocapSkeleton::get_target_bone);
    ClassDB::bind_method(D_METHOD("validate", "skeleton", "skeleton_kind"), &MocapSkeleton::validate,
                         DEFVAL(-1));
    ClassDB::bind_method(D_METHOD("calibrate", "receiver", "avatar", "skeleton"), &MocapSkeleton::calibrate);
    ClassDB::bind_method(D_METHOD("calibrate_reference_pose", "skeleton"),
                         &MocapSkeleton::calibrate_reference_pose);
    ClassDB::bind_method(D_METHOD("clear_calibration"), &MocapSkeleton::clear_calibration);
    ClassDB::bind_method(D_METHOD("is_calibrated"), &MocapSkeleton::is_calibrated);
    ClassDB::bind_static_method("MocapSkeleton", D_METHOD("get_axis_bone_names", "skeleton_kind"),
                                &MocapSkeleton::get_axis_bone_names,
                                DEFVAL(AxisMocapReceiver::SKELETON_AXIS_STUDIO));
    ClassDB::bind_static_method("MocapSkeleton", D_METHOD("get_body_bone_names", "skeleton_kind"),
                                &MocapSkeleton::get_body_bone_names,
                                DEFVAL(AxisMocapReceiver::SKELETON_AXIS_STUDIO));
    ClassDB::bind_static_method("MocapSkeleton", D_METHOD("get_hand_bone_names", "left", "skeleton_kind"),
                                &MocapSkeleton::get_hand_bone_names,
                                DEFVAL(AxisMocapReceiver::SKELETON_AXIS_STUDIO));
    ClassDB::bind_static_method("MocapSkeleton", D_METHOD("get_preset_names"),
                                &MocapSkeleton::get_preset_names);

    // Deprecated: the receiver's skeleton_kind is the one source of truth. Kept (stored, not shown)
    // as the kind the map was made for, so old files load and a mismatch can be reported.
    ADD_PROPERTY(PropertyInfo(Variant::INT, "source_skeleton", PROPERTY_HINT_ENUM,
                              "Axis Studio,Axis Neuron (legacy)", PROPERTY_USAGE_STORAGE),
                 "set_source_skeleton", "get_source_skeleton");
    // Stored, not shown: the mapping table (addons/axis_mocap/editor) is its editor.
    ADD_PROPERTY(
        PropertyInfo(Variant::DICTIONARY, "bone_map", PROPERTY_HINT_NONE, "", PROPERTY_USAGE_STORAGE),
        "set_bone_map", "get_bone_map");
    ADD_GROUP("Hips", "");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "hips_mode", PROPERTY_HINT_ENUM, "Off,On,Scaled"),
                 "set_hips_mode", "get_hips_mode");
    ADD_PROPERTY(PropertyInfo(Variant::FLOAT, "hips_scale", PROPERTY_HINT_RANGE, "0,10,0.001,or_greater"),
                 "set_hips_scale", "get_hips_scale");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "lock_horizontal"), "set_lock_horizontal",
                 "get_lock_horizontal");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "lock_vertical"), "set_lock_vertical", "get_lock_vertical");
    ADD_PROPERTY(PropertyInfo(Variant::FLOAT, "floor_offset", PROPERTY_HINT_RANGE,
                              "-2,2,0.001,or_less,or_greater,suffix:m"),
                 "set_floor_offset", "get_floor_offset");
    ADD_PROPERTY(PropertyInfo(Variant::FLOAT, "facing_yaw", PROPERTY_HINT_RANGE, "-180,180,0.1,degrees"),
                 "set_facing_yaw", "get_facing_yaw");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "rig_frame", PROPERTY_HINT_ENUM,
                              "Auto,Rest Pose,Model Root,Skeleton Space"),
                 "set_rig_frame", "get_rig_frame");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "root_motion"), "set_root_motion", "get_root_motion");
    ADD_GROUP("Bones", "");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "mirror"), "set_mirror", "get_mirror");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "enable_body"), "set_enable_body", "get_enable_body");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "enable_left_hand"), "set_enable_left_hand",
                 "get_enable_left_hand");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "enable_right_hand"), "set_enable_right_hand",
                 "get_enable_right_hand");
    ADD_GROUP("Smoothing", "");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "filter_enabled"), "set_filter_enabled", "get_filter_enabled");
    ADD_PROPERTY(
        PropertyInfo(Variant::FLOAT, "filter_min_cutoff", PROPERTY_HINT_RANGE, "0.001,30,0.001,suffix:Hz"),
        "set_filter_min_cutoff", "get_filter_min_cutoff");
    ADD_PROPERTY(PropertyInfo(Variant::FLOAT, "filter_beta", PROPERTY_HINT_RANGE, "0,10,0.001,or_greater"),
                 "set_filter_beta", "get_filter_beta");
    ADD_PROPERTY(
        PropertyInfo(Variant::FLOAT, "interpolation_delay", PROPERTY_HINT_RANGE, "0,0.5,0.001,suffix:s"),
        "set_interpolation_delay", "get_interpolation_delay");
    ADD_GROUP("", "");
    // Stored, not shown: an opaque float layout (core/retarget/calibration.h), edited by Calibrate.
    ADD_PROPERTY(PropertyInfo(Variant::PACKED_FLOAT32_ARRAY, "calibration", PROPERTY_HINT_NONE, "",
                              PROPERTY_USAGE_STORAGE),
                 "set_calibration", "get_calibration");

    BIND_ENUM_CONSTANT(HIPS_OFF);
    BIND_ENUM_CONSTANT(HIPS_ON);
    BIND_ENUM_CONSTANT(HIPS_SCALED);
    BIND_ENUM_CONSTANT(RIG_FRAME_AUTO);
    BIND_ENUM_CONSTANT(RIG_FRAME_REST_POSE);
    BIND_ENUM_CONSTANT(RIG_FRAME_MODEL_ROOT);
    BIND_ENUM_CONSTANT(RIG_FRAME_SKELETON);
}
