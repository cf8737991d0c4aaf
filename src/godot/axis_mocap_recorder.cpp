#include "axis_mocap_recorder.h"

#include "assign_changed.h"
#include "bind_macros.h"
#include "core/io/bvh_motion_writer.h"
#include "godot_conversions.h"
#include "node_path_target.h"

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

void AxisMocapRecorder::set_modifier(const NodePath& p_path) {
    if (axis_godot::assign_changed(modifier_path, p_path)) {
        update_configuration_warnings();
    }
}

void AxisMocapRecorder::set_animation_player(const NodePath& p_path) {
    if (axis_godot::assign_changed(animation_player_path, p_path)) {
        update_configuration_warnings();
    }
}

AxisMocapModifier3D* AxisMocapRecorder::find_modifier() const {
    return axis_godot::node_path_target<AxisMocapModifier3D>(*this, modifier_path);
}

AnimationPlayer* AxisMocapRecorder::find_player() const {
    return axis_godot::node_path_target<AnimationPlayer>(*this, animation_player_path);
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
    int64_t avatar = -1;
    AxisMocapReceiver* receiver = modifier->followed_avatar(avatar);
    ERR_FAIL_NULL_V_MSG(receiver, false, "AxisMocapRecorder: the modifier has no receiver.");
    ERR_FAIL_COND_V_MSG(avatar < 0, false, "AxisMocapRecorder: the modifier's avatar is not in the stream.");
    // Every stream frame of the avatar from now on, in order, whatever the render rate.
    tap = receiver->open_stream_tap(avatar);
    ERR_FAIL_COND_V_MSG(tap < 0, false, "AxisMocapRecorder: could not open the receiver's stream.");
    recorded_receiver = ObjectID(receiver->get_instance_id());
    recorded_modifier = ObjectID(modifier->get_instance_id());
    // The rig is captured with the first recorded frame (the modifier may not be set up yet).
    recorded_setup = 0;
    first_time = -1.0;
    last_time = 0.0;
    first_timecode = Dictionary();
    first_frame_index = 0;
    stopped_frames = 0;
    stopped_dropped = 0;
    recorder = axis::TakeRecorder();
    source_recorder = axis::TakeRecorder();
    source_recorder.begin_source(receiver->source_skeleton());
    recording = true;
    set_process_internal(true);
    emit_signal(AXIS_NAME(recording_started), current_take);
    return true;
}

uint64_t AxisMocapRecorder::dropped_frames() const {
    uint64_t missing = 0;
    for (const axis::FrameGap& gap : recorder.gaps()) {
        missing += gap.missing();
    }
    return missing;
}

void AxisMocapRecorder::end_tap() {
    if (AxisMocapReceiver* receiver =
            Object::cast_to<AxisMocapReceiver>(ObjectDB::get_instance(recorded_receiver))) {
        receiver->close_stream_tap(tap);
    }
    tap = -1;
    set_process_internal(false);
}

void AxisMocapRecorder::pull_stream() {
    AxisMocapReceiver* receiver =
        Object::cast_to<AxisMocapReceiver>(ObjectDB::get_instance(recorded_receiver));
    AxisMocapModifier3D* modifier =
        Object::cast_to<AxisMocapModifier3D>(ObjectDB::get_instance(recorded_modifier));
    if (!recording || receiver == nullptr || modifier == nullptr || tap < 0) {
        return;
    }
    while (const axis::PerformerFrame* frame = receiver->next_stream_frame(tap)) {
        if (!modifier->applied_pose(*frame, applied)) {
            continue; // the modifier cannot drive its rig (yet): nothing to record for this frame
        }
        if (recorded_setup == 0) {
            recorded_setup = applied.setup_revision;
            recorder.begin_target(*applied.skeleton, applied.position_bones());
            recorder.reserve(120 * 60);
            first_time = applied.time_s;
            first_frame_index = applied.frame_index;
            if (applied.timecode) {
                first_timecode["hour"] = int64_t(applied.timecode->hour);
                first_timecode["minute"] = int64_t(applied.timecode->minute);
                first_timecode["second"] = int64_t(applied.timecode->second);
                first_timecode["frame"] = int64_t(applied.timecode->frame);
                first_timecode["rate_code"] = int64_t(applied.timecode->rate_code);
            }
        } else if (recorded_setup != applied.setup_revision) {
            // The rig or mapping changed under the take: its keys would no longer match the tracks.
            UtilityFunctions::push_warning(
                "AxisMocapRecorder: the modifier was reconfigured; the take ends here.");
            recording = false;
            end_tap();
            return;
        }
        // Keys at stream time (when the frame arrived), not at render time.
        if (recorder.add_applied(applied)) {
            last_time = applied.time_s - first_time;
            if (export_bvh) {
                source_recorder.add_source_pose(frame->receive_s(), frame->frame_index, frame->pose);
            }
        }
    }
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
    pull_stream(); // the frames that arrived since the last process belong to the take
    recording = false;
    end_tap();
    stopped_frames = recorder.frame_count();
    stopped_dropped = int(dropped_frames());
    axis::KeyReductionBounds bounds;
    bounds.rotation_degrees = float(rotation_tolerance_deg);
    bounds.position_metres = float(position_tolerance_m);
    const axis::Take take = recorder.finish(bounds);
    last_time = take.length; // on the stream clock the keys use
    const Ref<Animation> animation = build_animation(take);
    // Where the take sits in the performance: the first frame's stream identity.
    animation->set_meta("axis_first_frame_index", int64_t(first_frame_index));
    animation->set_meta("axis_dropped_frames", int64_t(stopped_dropped));
    if (!first_timecode.is_empty()) {
        animation->set_meta("axis_timecode", first_timecode);
    }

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
        recorder = axis::TakeRecorder();
        source_recorder = axis::TakeRecorder();
        emit_signal(AXIS_NAME(recording_stopped), current_take, animation);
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
    last_bvh_path = String();
    if (export_bvh && !write_take_bvh(name)) {
        // The AnimationLibrary is still saved below: one failed export loses nothing else.
        last_bvh_path = String();
    }
    recorder = axis::TakeRecorder();
    source_recorder = axis::TakeRecorder();
    emit_signal(AXIS_NAME(recording_stopped), name, animation);
    if (!library_path.is_empty() && save_library(library)) {
        emit_signal(AXIS_NAME(take_saved), library_path);
    }
    return animation;
}

namespace {

// The core BVH exporter's output on a FileAccess (res://, user:// and absolute paths alike).
class FileAccessBvhOutput : public axis::BvhOutput {
  public:
    explicit FileAccessBvhOutput(const Ref<FileAccess>& p_file) : file(p_file) {}
    bool write(const char* p_data, size_t p_size) override {
        bytes.resize(int64_t(p_size));
        memcpy(bytes.ptrw(), p_data, p_size);
        return file->store_buffer(bytes);
    }
    bool overwrite(uint64_t p_offset, const char* p_data, size_t p_size) override {
        file->seek(p_offset);
        const bool ok = write(p_data, p_size);
        file->seek_end();
        return ok;
    }

  private:
    Ref<FileAccess> file;
    PackedByteArray bytes;
};

} // namespace

bool AxisMocapRecorder::write_take_bvh(const String& p_name) {
    // Next to the AnimationLibrary, on the performer's skeleton (the hierarchy the stream used) or
    // on the rig's, through the exporter `axis-mocap bvh` uses (the same frame rules).
    const String dir = library_path.is_empty() ? String("user://") : library_path.get_base_dir();
    const String path = dir.path_join(p_name.validate_filename() + ".bvh");
    const Ref<FileAccess> file = FileAccess::open(path, FileAccess::WRITE);
    if (file.is_null()) {
        UtilityFunctions::push_error("AxisMocapRecorder: could not write ", path, " (error ",
                                     int64_t(FileAccess::get_open_error()), ").");
        return false;
    }
    FileAccessBvhOutput output(file);
    axis::BvhExportReport report;
    std::string error;
    const bool written = (bvh_on_rig ? recorder : source_recorder).export_bvh(output, 0, &report, &error);
    file->close();
    if (!written) {
        UtilityFunctions::push_error("AxisMocapRecorder: BVH export of ", path, " failed: ", to_godot(error));
        return false;
    }
    // Missing frames are the take's dropped frames (get_dropped_frames()); the rest is news.
    if (report.breaks > 0 || report.held_values > 0 || report.repeated > 0) {
        UtilityFunctions::push_warning("AxisMocapRecorder: ", path, ": ", to_godot(report.describe()), ".");
    }
    last_bvh_path = path;
    emit_signal(AXIS_NAME(take_saved), path);
    return true;
}

void AxisMocapRecorder::_notification(int p_what) {
    if (p_what == NOTIFICATION_INTERNAL_PROCESS) {
        pull_stream();
        return;
    }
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
    AXIS_BIND_METHOD(get_configuration_warnings);
    AXIS_BIND_STATIC_METHOD(free_take_name, "library", "name");
    AXIS_BIND_METHOD_DEFVAL(start, ("take_name"), DEFVAL(String()));
    AXIS_BIND_METHODS(stop, is_recording, get_recorded_frames, get_recorded_length, get_dropped_frames,
                      get_last_bvh_path);

    AXIS_BIND_PROPERTY_NODE_PATH(modifier, "path", "AxisMocapModifier3D");
    AXIS_BIND_PROPERTY_NODE_PATH(animation_player, "path", "AnimationPlayer");
    AXIS_BIND_PROPERTY(STRING, library_path, "path", PROPERTY_HINT_SAVE_FILE, "*.res,*.tres");
    AXIS_BIND_PROPERTY(STRING, library_name, "name");
    AXIS_BIND_PROPERTY(STRING, take_name, "name");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, rotation_tolerance_deg, "degrees", "0,5,0.001,degrees");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, position_tolerance_m, "metres", "0,0.05,0.0001,suffix:m");
    AXIS_BIND_PROPERTY(BOOL, export_bvh, "enabled");
    AXIS_BIND_PROPERTY(BOOL, bvh_on_rig, "enabled");

    AXIS_ADD_SIGNAL(recording_started, AXIS_ARG(STRING, "take_name"));
    AXIS_ADD_SIGNAL(recording_stopped, AXIS_ARG(STRING, "take_name"),
                    PropertyInfo(Variant::OBJECT, "animation", PROPERTY_HINT_RESOURCE_TYPE, "Animation"));
    AXIS_ADD_SIGNAL(take_saved, AXIS_ARG(STRING, "path"));
}
