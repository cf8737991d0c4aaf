#include "axis_mocap_recorder.h"

#include "godot_conversions.h"

#include <godot_cpp/classes/dir_access.hpp>
#include <godot_cpp/classes/editor_file_system.hpp>
#include <godot_cpp/classes/editor_interface.hpp>
#include <godot_cpp/classes/engine.hpp>
#include <godot_cpp/classes/file_access.hpp>
#include <godot_cpp/classes/resource_loader.hpp>
#include <godot_cpp/classes/resource_saver.hpp>
#include <godot_cpp/classes/skeleton3d.hpp>
#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/variant/callable_method_pointer.hpp>
#include <godot_cpp/variant/utility_functions.hpp>
#include <vector>

using namespace godot;
using axis_godot::to_godot;

AxisMocapModifier3D* AxisMocapRecorder::find_modifier() const {
    if (modifier_path.is_empty() || !is_inside_tree()) {
        return nullptr;
    }
    return Object::cast_to<AxisMocapModifier3D>(get_node_or_null(modifier_path));
}

AnimationPlayer* AxisMocapRecorder::find_player() const {
    if (animation_player_path.is_empty() || !is_inside_tree()) {
        return nullptr;
    }
    return Object::cast_to<AnimationPlayer>(get_node_or_null(animation_player_path));
}

bool AxisMocapRecorder::start(const String& p_take_name) {
    ERR_FAIL_COND_V_MSG(recording, false, "AxisMocapRecorder: already recording.");
    AxisMocapModifier3D* modifier = find_modifier();
    ERR_FAIL_NULL_V_MSG(modifier, false,
                        "AxisMocapRecorder: `modifier` does not point to an AxisMocapModifier3D.");
    Skeleton3D* target_node = modifier->get_skeleton();
    ERR_FAIL_NULL_V_MSG(target_node, false,
                        "AxisMocapRecorder: the modifier is not a child of a Skeleton3D.");

    // Track paths are relative to the node the AnimationPlayer animates (its root_node), so the
    // clip plays back on that player; without a player, relative to the skeleton's scene owner.
    Node* root = nullptr;
    if (AnimationPlayer* player = find_player()) {
        root = player->get_node_or_null(player->get_root_node());
    }
    if (root == nullptr) {
        root = target_node->get_owner() ? target_node->get_owner() : target_node->get_parent();
    }
    ERR_FAIL_NULL_V_MSG(root, false, "AxisMocapRecorder: no animation root node.");
    skeleton_path = root->get_path_to(target_node);

    current_take = p_take_name.is_empty() ? take_name : p_take_name;
    if (current_take.is_empty()) {
        current_take = "take";
    }
    // The modifier may not have run yet (no frame, or first pass pending): the rig is captured with
    // the first recorded pose instead.
    skeleton = axis::TargetSkeleton();
    recorded_modifier = ObjectID(modifier->get_instance_id());
    recorded_setup = 0;
    first_time = -1.0;
    last_time = 0.0;
    last_pose_time = -1.0;
    recorder = axis::TakeRecorder();
    recording = true;
    const Callable callback = callable_mp(this, &AxisMocapRecorder::on_pose_applied);
    if (!modifier->is_connected("pose_applied", callback)) {
        modifier->connect("pose_applied", callback);
    }
    emit_signal("recording_started", current_take);
    return true;
}

void AxisMocapRecorder::on_pose_applied() {
    if (!recording) {
        return;
    }
    AxisMocapModifier3D* modifier =
        Object::cast_to<AxisMocapModifier3D>(ObjectDB::get_instance(recorded_modifier));
    if (modifier == nullptr) {
        return;
    }
    if (recorded_setup == 0) {
        recorded_setup = modifier->get_setup_revision();
        skeleton = modifier->target_skeleton();
        std::vector<int> position_bones;
        for (int b = 0; b < skeleton.size(); ++b) {
            if (modifier->retargeter().drives_position(b)) {
                position_bones.push_back(b);
            }
        }
        recorder.begin_target(skeleton, position_bones);
        recorder.reserve(60 * 60);
    } else if (recorded_setup != modifier->get_setup_revision()) {
        // The rig or mapping changed under the take: its keys would no longer match the tracks.
        UtilityFunctions::push_warning(
            "AxisMocapRecorder: the modifier was reconfigured; the take ends here.");
        recording = false;
        return;
    }
    const double pose_time = modifier->last_pose_time();
    if (pose_time <= last_pose_time) {
        return; // the same stream frame, shown again
    }
    last_pose_time = pose_time;
    if (first_time < 0.0) {
        first_time = pose_time;
    }
    last_time = pose_time - first_time;
    recorder.add_target_pose(last_time, modifier->last_frame_index(), modifier->last_pose());
}

Ref<Animation> AxisMocapRecorder::build_animation(const axis::Take& p_take) const {
    Ref<Animation> animation;
    animation.instantiate();
    const String base = String(skeleton_path);
    for (const axis::BoneTrack& track : p_take.tracks) {
        const NodePath path(base + String(":") + to_godot(track.bone));
        if (!track.rotation.empty()) {
            const int32_t index = animation->add_track(Animation::TYPE_ROTATION_3D);
            animation->track_set_path(index, path);
            for (const axis::RotationKey& key : track.rotation) {
                animation->rotation_track_insert_key(index, key.time, to_godot(key.value));
            }
        }
        if (!track.position.empty()) {
            const int32_t index = animation->add_track(Animation::TYPE_POSITION_3D);
            animation->track_set_path(index, path);
            for (const axis::PositionKey& key : track.position) {
                animation->position_track_insert_key(index, key.time, to_godot(key.value));
            }
        }
    }
    animation->set_length(p_take.length > 0 ? p_take.length : 0.001);
    return animation;
}

String AxisMocapRecorder::free_take_name(const Ref<AnimationLibrary>& p_library, const String& p_name) {
    auto taken = [&p_library](const String& p_candidate) {
        return p_library.is_valid() && p_library->has_animation(p_candidate);
    };
    if (p_name.is_empty()) {
        for (int i = 1;; ++i) {
            const String candidate = "take_" + String::num_int64(i).pad_zeros(3);
            if (!taken(candidate)) {
                return candidate;
            }
        }
    }
    if (!taken(p_name)) {
        return p_name;
    }
    for (int i = 2;; ++i) {
        const String candidate = p_name + String("_") + String::num_int64(i);
        if (!taken(candidate)) {
            return candidate;
        }
    }
}

bool AxisMocapRecorder::save_library(const Ref<AnimationLibrary>& p_library) {
    const String extension = library_path.get_extension().to_lower();
    const String temp_path = library_path.get_base_dir().path_join(
        "." + library_path.get_file().get_basename() + String(".saving.") + extension);
    // Written next to the target and renamed over it, so a failed save leaves the old library.
    const int32_t flags = extension == "res" ? ResourceSaver::FLAG_COMPRESS : ResourceSaver::FLAG_NONE;
    const Error saved = ResourceSaver::get_singleton()->save(p_library, temp_path, flags);
    if (saved != OK) {
        if (FileAccess::file_exists(temp_path)) {
            DirAccess::remove_absolute(temp_path);
        }
        UtilityFunctions::push_error("AxisMocapRecorder: could not save ", temp_path, " (error ",
                                     int64_t(saved), "); ", library_path, " is unchanged.");
        return false;
    }
    const Error renamed = DirAccess::rename_absolute(temp_path, library_path);
    if (renamed != OK) {
        DirAccess::remove_absolute(temp_path);
        UtilityFunctions::push_error("AxisMocapRecorder: could not replace ", library_path, " (error ",
                                     int64_t(renamed), "); it is unchanged.");
        return false;
    }
    if (p_library->get_path() != library_path) {
        p_library->take_over_path(library_path);
    }
    if (Engine::get_singleton()->is_editor_hint()) {
        if (EditorInterface* editor = EditorInterface::get_singleton()) {
            if (EditorFileSystem* files = editor->get_resource_filesystem()) {
                files->update_file(library_path);
            }
        }
    }
    return true;
}

Ref<Animation> AxisMocapRecorder::stop() {
    ERR_FAIL_COND_V_MSG(!recording && recorder.frame_count() == 0, Ref<Animation>(),
                        "AxisMocapRecorder: not recording.");
    recording = false;
    if (Object* modifier = ObjectDB::get_instance(recorded_modifier)) {
        const Callable callback = callable_mp(this, &AxisMocapRecorder::on_pose_applied);
        if (modifier->is_connected("pose_applied", callback)) {
            modifier->disconnect("pose_applied", callback);
        }
    }
    axis::KeyReductionBounds bounds;
    bounds.rotation_degrees = float(rotation_tolerance_deg);
    bounds.position_metres = float(position_tolerance_m);
    const axis::Take take = recorder.finish(bounds);
    recorder = axis::TakeRecorder();
    const Ref<Animation> animation = build_animation(take);

    AnimationPlayer* player = find_player();
    const StringName lib_name(library_name);
    Ref<AnimationLibrary> library;
    bool loadable = true;
    if (player && player->has_animation_library(lib_name)) {
        library = player->get_animation_library(lib_name);
    } else if (!library_path.is_empty() && FileAccess::file_exists(library_path)) {
        library = ResourceLoader::get_singleton()->load(library_path, "AnimationLibrary");
        loadable = library.is_valid();
    }
    if (!loadable) {
        // Never overwrite a library file that cannot be read back: the take is only returned.
        UtilityFunctions::push_error("AxisMocapRecorder: ", library_path,
                                     " exists but is not an AnimationLibrary; the take was not saved.");
        emit_signal("recording_stopped", current_take, animation);
        return animation;
    }
    if (library.is_null()) {
        library.instantiate();
    }
    const String name = free_take_name(library, current_take);
    library->add_animation(name, animation);
    if (player && !player->has_animation_library(lib_name)) {
        player->add_animation_library(lib_name, library);
    }
    current_take = name;
    emit_signal("recording_stopped", name, animation);
    if (!library_path.is_empty() && save_library(library)) {
        emit_signal("take_saved", library_path);
    }
    return animation;
}

void AxisMocapRecorder::_notification(int p_what) {
    if (p_what == NOTIFICATION_ENTER_TREE) {
        update_configuration_warnings(); // node paths resolve only inside the tree
    }
    if (p_what == NOTIFICATION_EXIT_TREE && recording) {
        // Leaving the scene (or closing the editor) ends the take; what was recorded is kept.
        stop();
    }
}

void AxisMocapRecorder::_bind_methods() {
    // The Scene dock calls the virtual; this makes the same list readable from scripts and tests.
    ClassDB::bind_method(D_METHOD("get_configuration_warnings"), &AxisMocapRecorder::get_configuration_warnings);
    ClassDB::bind_static_method("AxisMocapRecorder", D_METHOD("free_take_name", "library", "name"),
                                &AxisMocapRecorder::free_take_name);
    ClassDB::bind_method(D_METHOD("set_modifier", "path"), &AxisMocapRecorder::set_modifier);
    ClassDB::bind_method(D_METHOD("get_modifier"), &AxisMocapRecorder::get_modifier);
    ClassDB::bind_method(D_METHOD("set_animation_player", "path"), &AxisMocapRecorder::set_animation_player);
    ClassDB::bind_method(D_METHOD("get_animation_player"), &AxisMocapRecorder::get_animation_player);
    ClassDB::bind_method(D_METHOD("set_library_path", "path"), &AxisMocapRecorder::set_library_path);
    ClassDB::bind_method(D_METHOD("get_library_path"), &AxisMocapRecorder::get_library_path);
    ClassDB::bind_method(D_METHOD("set_library_name", "name"), &AxisMocapRecorder::set_library_name);
    ClassDB::bind_method(D_METHOD("get_library_name"), &AxisMocapRecorder::get_library_name);
    ClassDB::bind_method(D_METHOD("set_take_name", "name"), &AxisMocapRecorder::set_take_name);
    ClassDB::bind_method(D_METHOD("get_take_name"), &AxisMocapRecorder::get_take_name);
    ClassDB::bind_method(D_METHOD("set_rotation_tolerance_deg", "degrees"),
                         &AxisMocapRecorder::set_rotation_tolerance_deg);
    ClassDB::bind_method(D_METHOD("get_rotation_tolerance_deg"),
                         &AxisMocapRecorder::get_rotation_tolerance_deg);
    ClassDB::bind_method(D_METHOD("set_position_tolerance_m", "metres"),
                         &AxisMocapRecorder::set_position_tolerance_m);
    ClassDB::bind_method(D_METHOD("get_position_tolerance_m"), &AxisMocapRecorder::get_position_tolerance_m);
    ClassDB::bind_method(D_METHOD("start", "take_name"), &AxisMocapRecorder::start, DEFVAL(String()));
    ClassDB::bind_method(D_METHOD("stop"), &AxisMocapRecorder::stop);
    ClassDB::bind_method(D_METHOD("is_recording"), &AxisMocapRecorder::is_recording);
    ClassDB::bind_method(D_METHOD("get_recorded_frames"), &AxisMocapRecorder::get_recorded_frames);
    ClassDB::bind_method(D_METHOD("get_recorded_length"), &AxisMocapRecorder::get_recorded_length);

    ADD_PROPERTY(PropertyInfo(Variant::NODE_PATH, "modifier", PROPERTY_HINT_NODE_PATH_VALID_TYPES,
                              "AxisMocapModifier3D"),
                 "set_modifier", "get_modifier");
    ADD_PROPERTY(PropertyInfo(Variant::NODE_PATH, "animation_player", PROPERTY_HINT_NODE_PATH_VALID_TYPES,
                              "AnimationPlayer"),
                 "set_animation_player", "get_animation_player");
    ADD_PROPERTY(PropertyInfo(Variant::STRING, "library_path", PROPERTY_HINT_SAVE_FILE, "*.res,*.tres"),
                 "set_library_path", "get_library_path");
    ADD_PROPERTY(PropertyInfo(Variant::STRING, "library_name"), "set_library_name", "get_library_name");
    ADD_PROPERTY(PropertyInfo(Variant::STRING, "take_name"), "set_take_name", "get_take_name");
    ADD_PROPERTY(
        PropertyInfo(Variant::FLOAT, "rotation_tolerance_deg", PROPERTY_HINT_RANGE, "0,5,0.001,degrees"),
        "set_rotation_tolerance_deg", "get_rotation_tolerance_deg");
    ADD_PROPERTY(
        PropertyInfo(Variant::FLOAT, "position_tolerance_m", PROPERTY_HINT_RANGE, "0,0.05,0.0001,suffix:m"),
        "set_position_tolerance_m", "get_position_tolerance_m");

    ADD_SIGNAL(MethodInfo("recording_started", PropertyInfo(Variant::STRING, "take_name")));
    ADD_SIGNAL(
        MethodInfo("recording_stopped", PropertyInfo(Variant::STRING, "take_name"),
                   PropertyInfo(Variant::OBJECT, "animation", PROPERTY_HINT_RESOURCE_TYPE, "Animation")));
    ADD_SIGNAL(MethodInfo("take_saved", PropertyInfo(Variant::STRING, "path")));
}
