#include "mocap_skeleton.h"

#include "axis_mocap_receiver.h"
#include "bind_macros.h"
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

} // namespace

void MocapSkeleton::changed() {
    ++revision;
    emit_changed();
}

axis::SkeletonKind MocapSkeleton::core_kind() const {
    return axis_godot::to_core(source_skeleton);
}

void MocapSkeleton::set_bone_map(const Dictionary& p_map) {
    // An equal copy (by content, whatever the key order) is no change; our own Dictionary handed
    // back (get_bone_map() shares it) may have been edited in place, so it counts as one.
    if (bone_map == p_map && !UtilityFunctions::is_same(bone_map, p_map)) {
        return;
    }
    bone_map = p_map.duplicate();
    changed();
}

static_assert(int(axis::RigFrameMode::Auto) == MocapSkeleton::RIG_FRAME_AUTO &&
                  int(axis::RigFrameMode::RestPose) == MocapSkeleton::RIG_FRAME_REST_POSE &&
                  int(axis::RigFrameMode::ModelRoot) == MocapSkeleton::RIG_FRAME_MODEL_ROOT &&
                  int(axis::RigFrameMode::Skeleton) == MocapSkeleton::RIG_FRAME_SKELETON,
              "MocapSkeleton::RigFrame follows axis::RigFrameMode");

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
    settings.reference = reference_pose == REFERENCE_REST               ? axis::ReferencePose::Rest
                         : reference_pose == REFERENCE_AUTOMATIC_T_POSE ? axis::ReferencePose::Automatic
                                                                        : axis::ReferencePose::Auto;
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
        // Rest / automatic T-pose override the calibration's rig pose; its performer pose stays.
        const bool with_target = reference_pose == REFERENCE_AUTO || reference_pose == REFERENCE_CALIBRATED;
        axis::Calibration stored;
        if (!stored.from_floats(calibration.ptr(), size_t(calibration.size()), &error) ||
            !r_retargeter.set_calibration(stored, &error, with_target)) {
            if (r_error) {
                *r_error = "calibration ignored: " + to_godot(error);
            }
            r_retargeter.reset_calibration();
        }
    } else if (reference_pose == REFERENCE_CALIBRATED && r_error) {
        *r_error =
            "reference_pose is Calibrated but nothing is calibrated yet: the default reference is used";
    }
    return true;
}

Dictionary MocapSkeleton::auto_map(Skeleton3D* p_skeleton, int p_preset) {
    Dictionary result;
    ERR_FAIL_NULL_V(p_skeleton, result);
    const axis::TargetSkeleton target = axis_godot::target_from_skeleton(*p_skeleton);
    // The humanoid table an importer left on the skeleton (VRM humanBones, a BoneMap) comes first.
    axis::HumanoidTable humanoid;
    if (p_skeleton->has_meta(kHumanoidMeta)) {
        const Dictionary meta = p_skeleton->get_meta(kHumanoidMeta);
        humanoid.origin = to_std(String(meta.get("origin", "humanoid table")));
        const Dictionary bones = meta.get("bones", Dictionary());
        const Array roles = bones.keys();
        for (int64_t i = 0; i < roles.size(); ++i) {
            humanoid.bones.push_back({to_std(String(roles[i])), to_std(String(bones[roles[i]]))});
        }
    }
    const axis::AutoMapResult mapped =
        axis::auto_map(core_kind(), target, humanoid.bones.empty() ? nullptr : &humanoid);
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
    if (bone_map != map) {
        bone_map = map;
        changed();
    }

    // Every decision: by the file's table, by name, by structure, or left out, and why.
    Array decisions;
    for (const axis::AutoMapDecision& d : mapped.decisions) {
        Dictionary entry;
        entry["axis"] = to_godot(table.names[size_t(d.source)]);
        entry["target"] = d.target >= 0 ? to_godot(target.names[size_t(d.target)]) : String();
        entry["how"] = String(axis::auto_map_how_name(d.how));
        entry["why"] = to_godot(d.why);
        decisions.push_back(entry);
    }
    Array notes;
    for (const auto& [bone, why] : mapped.target_notes) {
        Dictionary entry;
        entry["target"] = to_godot(target.names[size_t(bone)]);
        entry["why"] = to_godot(why);
        notes.push_back(entry);
    }

    result["mapped"] = int64_t(mapped.mapping.mapped_count());
    result["unmapped_axis"] = unmapped_axis;
    result["unmapped_target"] = unmapped_target;
    result["scores"] = scores;
    result["decisions"] = decisions;
    result["target_notes"] = notes;
    result["table"] = to_godot(mapped.table_origin);
    result["from_table"] = int64_t(mapped.from_table);
    result["by_name"] = int64_t(mapped.by_name);
    result["by_structure"] = int64_t(mapped.by_structure);
    return result;
}

void MocapSkeleton::clear_mapping() {
    if (bone_map.is_empty()) {
        return;
    }
    // A new Dictionary rather than clear(): a copy someone took with get_bone_map() (an undo
    // snapshot, say) shares storage with ours and must keep its contents.
    bone_map = Dictionary();
    changed();
}

void MocapSkeleton::set_target_bone(const String& p_axis_bone, const String& p_target_bone) {
    ERR_FAIL_COND_MSG(axis::find_bone(core_kind(), to_std(p_axis_bone)) < 0,
                      "Not a bone of the source skeleton: " + p_axis_bone);
    if (get_target_bone(p_axis_bone) == p_target_bone) {
        return; // also "" for a bone the map does not have
    }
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
        p_skeleton_kind < 0 ? core_kind()
                            : axis_godot::to_core(AxisMocapReceiver::SkeletonKind(p_skeleton_kind));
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
                                      const char* p_caller, bool p_rig_pose_is_reference) {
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
    if (p_rig_pose_is_reference) {
        retargeter.calibrate(p_source_pose, rig_pose);
    } else {
        retargeter.calibrate_performer(p_source_pose, rig_pose); // on top of the automatic T-pose
    }
    axis::Calibration stored = retargeter.calibration();
    if (!retargeter.has_calibrated_target()) {
        stored.target_local.clear(); // the default reference, whatever the rig becomes
    }
    std::vector<float> floats;
    stored.to_floats(floats);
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
    return store_calibration(p_receiver->source_skeleton(), *source_pose, p_skeleton, "calibrate", false);
}

bool MocapSkeleton::calibrate_reference_pose(Skeleton3D* p_skeleton) {
    ERR_FAIL_NULL_V(p_skeleton, false);
    const axis::SourceSkeleton source = axis::SourceSkeleton::standard(core_kind());
    return store_calibration(source, axis::SourcePose::rest(source), p_skeleton, "calibrate_reference_pose",
                             true);
}

void MocapSkeleton::clear_calibration() {
    if (calibration.is_empty()) {
        return;
    }
    calibration.clear();
    changed();
}

PackedStringArray MocapSkeleton::get_axis_bone_names(AxisMocapReceiver::SkeletonKind p_kind) {
    return to_godot_names(axis::axis_bone_names(axis_godot::to_core(p_kind), axis::kGroupAll));
}

PackedStringArray MocapSkeleton::get_body_bone_names(AxisMocapReceiver::SkeletonKind p_kind) {
    return to_godot_names(axis::axis_bone_names(axis_godot::to_core(p_kind), axis::kGroupBody));
}

PackedStringArray MocapSkeleton::get_hand_bone_names(bool p_left, AxisMocapReceiver::SkeletonKind p_kind) {
    return to_godot_names(axis::axis_bone_names(axis_godot::to_core(p_kind),
                                                p_left ? axis::kGroupLeftHand : axis::kGroupRightHand));
}

PackedStringArray MocapSkeleton::get_preset_names() {
    PackedStringArray names;
    // One matcher recognises every supported naming convention, so there is nothing to choose yet.
    names.push_back("Auto-detect");
    return names;
}

void MocapSkeleton::_bind_methods() {
    AXIS_BIND_METHOD_DEFVAL(auto_map, ("skeleton", "preset"), DEFVAL(0));
    AXIS_BIND_METHODS(clear_mapping, clear_calibration, is_calibrated);
    AXIS_BIND_METHOD(set_target_bone, "axis_bone", "target_bone");
    AXIS_BIND_METHOD(get_target_bone, "axis_bone");
    AXIS_BIND_METHOD_DEFVAL(validate, ("skeleton", "skeleton_kind"), DEFVAL(-1));
    AXIS_BIND_METHOD(calibrate, "receiver", "avatar", "skeleton");
    AXIS_BIND_METHOD(calibrate_reference_pose, "skeleton");
    const Variant studio = AxisMocapReceiver::SKELETON_AXIS_STUDIO;
    AXIS_BIND_STATIC_METHOD_DEFVAL(get_axis_bone_names, ("skeleton_kind"), studio);
    AXIS_BIND_STATIC_METHOD_DEFVAL(get_body_bone_names, ("skeleton_kind"), studio);
    AXIS_BIND_STATIC_METHOD_DEFVAL(get_hand_bone_names, ("left", "skeleton_kind"), studio);
    AXIS_BIND_STATIC_METHOD(get_preset_names);

    // Deprecated: the receiver's skeleton_kind is the one source of truth. Kept (stored, not shown)
    // as the kind the map was made for, so old files load and a mismatch can be reported.
    AXIS_BIND_PROPERTY_ENUM(source_skeleton, "kind", "Axis Studio,Axis Neuron (legacy)",
                            PROPERTY_USAGE_STORAGE);
    // Stored, not shown: the mapping table (addons/axis_mocap/editor) is its editor.
    AXIS_BIND_STORED_PROPERTY(DICTIONARY, bone_map, "map");
    ADD_GROUP("Hips", "");
    AXIS_BIND_PROPERTY_ENUM(hips_mode, "mode", "Off,On,Scaled");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, hips_scale, "scale", "0,10,0.001,or_greater");
    AXIS_BIND_PROPERTY(BOOL, lock_horizontal, "enabled");
    AXIS_BIND_PROPERTY(BOOL, lock_vertical, "enabled");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, floor_offset, "metres", "-2,2,0.001,or_less,or_greater,suffix:m");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, facing_yaw, "degrees", "-180,180,0.1,or_less,or_greater,degrees");
    AXIS_BIND_PROPERTY_ENUM(rig_frame, "frame", "Auto,Rest Pose,Model Root,Skeleton Space");
    AXIS_BIND_PROPERTY_ENUM(reference_pose, "pose", "Auto,Rest,Automatic T-Pose,Calibrated");
    AXIS_BIND_PROPERTY(BOOL, root_motion, "enabled");
    ADD_GROUP("Bones", "");
    AXIS_BIND_PROPERTY(BOOL, mirror, "enabled");
    AXIS_BIND_PROPERTY(BOOL, enable_body, "enabled");
    AXIS_BIND_PROPERTY(BOOL, enable_left_hand, "enabled");
    AXIS_BIND_PROPERTY(BOOL, enable_right_hand, "enabled");
    ADD_GROUP("Smoothing", "");
    AXIS_BIND_PROPERTY(BOOL, filter_enabled, "enabled");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, filter_min_cutoff, "hz", "0.001,30,0.001,or_greater,suffix:Hz");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, filter_beta, "beta", "0,10,0.001,or_greater");
    AXIS_BIND_PROPERTY_RANGE(
        FLOAT, interpolation_delay, "seconds",
        axis_godot::range_hint(0, axis::InterpolationBuffer::kMaxDelaySeconds, "0.001,suffix:s"));
    ADD_GROUP("", "");
    // Stored, not shown: an opaque float layout (core/retarget/calibration.h), edited by Calibrate.
    AXIS_BIND_STORED_PROPERTY(PACKED_FLOAT32_ARRAY, calibration, "data");

    AXIS_BIND_ENUM_CONSTANTS(HIPS_OFF, HIPS_ON, HIPS_SCALED);
    AXIS_BIND_ENUM_CONSTANTS(RIG_FRAME_AUTO, RIG_FRAME_REST_POSE, RIG_FRAME_MODEL_ROOT, RIG_FRAME_SKELETON);
    AXIS_BIND_ENUM_CONSTANTS(REFERENCE_AUTO, REFERENCE_REST, REFERENCE_AUTOMATIC_T_POSE,
                             REFERENCE_CALIBRATED);
}
