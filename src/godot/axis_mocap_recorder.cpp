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

#include <atomic>
#include <thread>
#include <vector>

using namespace godot;
using axis_godot::to_godot;

// One stopped take: the worker finishes its keys, builds the Animation and (if needed) loads the
// library file; the main thread adds the Animation to the library; the worker writes the file.
struct AxisMocapRecorder::Finalizing {
    enum Stage { Building, Built, Writing, Written };

    String take;
    axis::TakeRecorder recorder;
    axis::TakeRecorder source_recorder; // for the BVH export only
    String skeleton_path;
    String library_path;
    double rotation_tolerance = 0;
    uint32_t first_frame_index = 0;
    int dropped = 0;
    Dictionary first_timecode;
    bool load_library = false; // no player library: the worker reads library_path
    bool export_bvh = false;
    bool bvh_on_rig = false;

    std::thread worker;
    std::atomic<int> stage{Building};
    std::atomic<int> tracks_done{0};
    std::atomic<int> tracks_total{1};
    // Set by the worker before it moves `stage` on, read by the main thread after.
    Ref<Animation> animation;
    Ref<AnimationLibrary> library; // the player's, the file's (loaded by the worker) or a new one
    bool library_unreadable = false;
    bool report_write = false;     // a file is being written: take_saved or take_save_failed follows
    Ref<AnimationLibrary> written; // what the worker saves: a copy not shared with anything
    String error;                  // why the file was not written; empty when it was
    // The BVH next to the library, written by the same worker (a long take's export would
    // otherwise stall the main thread): its path, and what the export said.
    String bvh_path;
    String bvh_error;   // the export failed: why
    String bvh_warning; // breaks, held values: the export's report

    void join() {
        if (worker.joinable()) {
            worker.join();
        }
    }
};

namespace {

// Worker thread: a new Animation nobody else holds yet, so building it off the main thread is safe.
Ref<Animation> build_animation(const axis::Take& p_take, const String& p_skeleton_path,
                               std::atomic<int>& r_tracks_done) {
    Ref<Animation> animation;
    animation.instantiate();
    for (const axis::BoneTrack& track : p_take.tracks) {
        const NodePath path(p_skeleton_path + String(":") + to_godot(track.bone));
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
        r_tracks_done.fetch_add(1, std::memory_order_relaxed);
    }
    animation->set_length(p_take.length > 0 ? p_take.length : 0.001);
    return animation;
}

// Worker thread: writes `p_library` (a copy only this thread uses) next to `p_path` and renames it
// over it, so a failed save leaves the old library. Returns why it failed, or an empty string.
String write_library(const Ref<AnimationLibrary>& p_library, const String& p_path) {
    const String extension = p_path.get_extension().to_lower();
    const String temp_path = p_path.get_base_dir().path_join("." + p_path.get_file().get_basename() +
                                                             String(".saving.") + extension);
    const int32_t flags = extension == "res" ? ResourceSaver::FLAG_COMPRESS : ResourceSaver::FLAG_NONE;
    const Error saved = ResourceSaver::get_singleton()->save(p_library, temp_path, flags);
    if (saved != OK) {
        if (FileAccess::file_exists(temp_path)) {
            DirAccess::remove_absolute(temp_path);
        }
        return "could not save " + temp_path + " (error " + String::num_int64(saved) + "); " + p_path +
               " is unchanged";
    }
    const Error renamed = DirAccess::rename_absolute(temp_path, p_path);
    if (renamed != OK) {
        DirAccess::remove_absolute(temp_path);
        return "could not replace " + p_path + " (error " + String::num_int64(renamed) + "); it is unchanged";
    }
    return String();
}

} // namespace

AxisMocapRecorder::AxisMocapRecorder() = default;

AxisMocapRecorder::~AxisMocapRecorder() {
    // NOTIFICATION_PREDELETE finished every take; a worker must never outlive its job.
    for (auto& job : finalizing) {
        job->join();
    }
}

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
    last_bvh_path = String();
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
    if (finalizing.empty()) {
        set_process_internal(false);
    }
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
            axis::KeyReductionBounds bounds;
            bounds.rotation_degrees = float(rotation_tolerance_deg);
            bounds.position_metres = float(position_tolerance_m);
            // Keys are reduced as frames arrive; every frame is kept only for a BVH on the rig.
            recorder.begin_target(*applied.skeleton, applied.position_bones(), bounds,
                                  export_bvh && bvh_on_rig);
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
            if (export_bvh && !bvh_on_rig) {
                source_recorder.add_source_pose(frame->receive_s(), frame->frame_index, frame->pose);
            }
        }
    }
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

bool AxisMocapRecorder::stop() {
    // A take the modifier's reconfiguration ended (pull_stream) still has its frames to finish.
    ERR_FAIL_COND_V_MSG(!recording && recorder.frame_count() == 0, false,
                        "AxisMocapRecorder: not recording.");
    pull_stream(); // the frames that arrived since the last process belong to the take
    recording = false;
    end_tap();
    stopped_frames = recorder.frame_count();
    stopped_dropped = int(dropped_frames());
    last_time = recorder.length(); // on the stream clock the keys use
    auto job = std::make_unique<Finalizing>();
    job->take = current_take;
    job->recorder = std::move(recorder); // vectors move: constant time, whatever the take's length
    if (export_bvh && !bvh_on_rig) {
        job->source_recorder = std::move(source_recorder);
    }
    job->skeleton_path = String(skeleton_path);
    job->library_path = library_path;
    job->first_frame_index = first_frame_index;
    job->dropped = stopped_dropped;
    job->first_timecode = first_timecode.duplicate();
    job->export_bvh = export_bvh;
    job->bvh_on_rig = bvh_on_rig;
    AnimationPlayer* player = find_player();
    if (player && player->has_animation_library(StringName(library_name))) {
        job->library = player->get_animation_library(StringName(library_name));
    } else {
        job->load_library = !library_path.is_empty() && FileAccess::file_exists(library_path);
    }
    Finalizing* raw = job.get();
    raw->worker = std::thread([raw]() {
        const axis::Take take = raw->recorder.finish();
        raw->tracks_total.store(take.tracks.empty() ? 1 : int(take.tracks.size()), std::memory_order_relaxed);
        if (!raw->export_bvh) {
            raw->recorder = axis::TakeRecorder(); // the keys are in `take` now
        }
        raw->animation = build_animation(take, raw->skeleton_path, raw->tracks_done);
        // Where the take sits in the performance: the first frame's stream identity.
        raw->animation->set_meta("axis_first_frame_index", int64_t(raw->first_frame_index));
        raw->animation->set_meta("axis_dropped_frames", int64_t(raw->dropped));
        if (!raw->first_timecode.is_empty()) {
            raw->animation->set_meta("axis_timecode", raw->first_timecode);
        }
        if (raw->load_library) {
            raw->library = ResourceLoader::get_singleton()->load(raw->library_path, "AnimationLibrary");
            raw->library_unreadable = raw->library.is_null();
        }
        raw->stage.store(Finalizing::Built, std::memory_order_release);
    });
    finalizing.push_back(std::move(job));
    recorder = axis::TakeRecorder();
    source_recorder = axis::TakeRecorder();
    set_process_internal(true); // polls the worker
    return true;
}

void AxisMocapRecorder::take_built(Finalizing& p_job) {
    p_job.join();
    const Ref<Animation> animation = p_job.animation;
    if (p_job.library_unreadable) {
        // Never overwrite a library file that cannot be read back: the take is only handed over.
        p_job.error = p_job.library_path + " exists but is not an AnimationLibrary; the take was not saved";
        UtilityFunctions::push_error("AxisMocapRecorder: ", p_job.error, ".");
        emit_signal(AXIS_NAME(recording_stopped), p_job.take, animation);
        emit_signal(AXIS_NAME(take_save_failed), p_job.library_path, p_job.error);
        p_job.stage.store(Finalizing::Written);
        return;
    }
    Ref<AnimationLibrary> library = p_job.library;
    if (library.is_null()) {
        library.instantiate();
    }
    p_job.library = library;
    const String name = free_take_name(library, p_job.take);
    library->add_animation(name, animation);
    const StringName lib_name(library_name);
    AnimationPlayer* player = find_player();
    if (player && !player->has_animation_library(lib_name)) {
        player->add_animation_library(lib_name, library);
    }
    p_job.take = name;
    if (p_job.export_bvh) {
        // Next to the AnimationLibrary (or in user://), named after the take's name in it.
        const String dir =
            p_job.library_path.is_empty() ? String("user://") : p_job.library_path.get_base_dir();
        p_job.bvh_path = dir.path_join(name.validate_filename() + ".bvh");
    }
    emit_signal(AXIS_NAME(recording_stopped), name, animation);
    if (p_job.library_path.is_empty() && !p_job.export_bvh) {
        p_job.stage.store(Finalizing::Written); // kept in memory only
        return;
    }
    // The worker saves a copy: the library itself stays the main thread's (the player plays from
    // it, the next take is added to it); the copy shares the Animations, which nobody changes.
    if (!p_job.library_path.is_empty()) {
        p_job.written = library->duplicate(false);
    }
    p_job.report_write = true;
    p_job.stage.store(Finalizing::Writing);
    Finalizing* raw = &p_job;
    raw->worker = std::thread([raw]() {
        if (raw->export_bvh) {
            // The AnimationLibrary is still saved below: one failed export loses nothing else.
            write_take_bvh(*raw);
            raw->recorder = axis::TakeRecorder();
            raw->source_recorder = axis::TakeRecorder();
        }
        if (raw->written.is_valid()) {
            raw->error = write_library(raw->written, raw->library_path);
            raw->written.unref();
        }
        raw->stage.store(Finalizing::Written, std::memory_order_release);
    });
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

void AxisMocapRecorder::take_written(Finalizing& p_job) {
    p_job.join();
    if (p_job.export_bvh) {
        if (!p_job.bvh_error.is_empty()) {
            UtilityFunctions::push_error("AxisMocapRecorder: ", p_job.bvh_error, ".");
            emit_signal(AXIS_NAME(take_save_failed), p_job.bvh_path, p_job.bvh_error);
        } else {
            if (!p_job.bvh_warning.is_empty()) {
                UtilityFunctions::push_warning("AxisMocapRecorder: ", p_job.bvh_path, ": ", p_job.bvh_warning,
                                               ".");
            }
            last_bvh_path = p_job.bvh_path;
            emit_signal(AXIS_NAME(take_saved), p_job.bvh_path);
        }
    }
    if (p_job.library_path.is_empty()) {
        return; // the BVH only: the library is kept in memory
    }
    if (!p_job.error.is_empty()) {
        UtilityFunctions::push_error("AxisMocapRecorder: ", p_job.error, ".");
        emit_signal(AXIS_NAME(take_save_failed), p_job.library_path, p_job.error);
        return;
    }
    if (p_job.library->get_path() != p_job.library_path) {
        p_job.library->take_over_path(p_job.library_path);
    }
    if (Engine::get_singleton()->is_editor_hint()) {
        if (EditorInterface* editor = EditorInterface::get_singleton()) {
            if (EditorFileSystem* files = editor->get_resource_filesystem()) {
                files->update_file(p_job.library_path);
            }
        }
    }
    emit_signal(AXIS_NAME(take_saved), p_job.library_path);
}

void AxisMocapRecorder::poll_finalizing(bool p_wait) {
    // In order: takes are added to the library (and named) in the order they were recorded.
    while (!finalizing.empty()) {
        Finalizing& job = *finalizing.front();
        if (p_wait) {
            job.join();
        }
        const int stage = job.stage.load(std::memory_order_acquire);
        if (stage == Finalizing::Building || (stage == Finalizing::Writing && !p_wait)) {
            return; // the worker is still at it
        }
        if (stage == Finalizing::Built) {
            take_built(job); // on to Writing, or Written when there is no file to write
            continue;
        }
        if (stage == Finalizing::Writing) {
            continue; // joined above: Written now
        }
        job.join();
        if (job.report_write) {
            take_written(job);
        }
        finalizing.erase(finalizing.begin());
    }
}

PackedStringArray AxisMocapRecorder::get_finalizing_takes() const {
    PackedStringArray names;
    for (const auto& job : finalizing) {
        names.push_back(job->take);
    }
    return names;
}

double AxisMocapRecorder::get_finalize_progress() const {
    if (finalizing.empty()) {
        return 1.0;
    }
    const Finalizing& job = *finalizing.front();
    const int stage = job.stage.load(std::memory_order_acquire);
    if (stage == Finalizing::Building) {
        // Building the Animation is most of the work before the file.
        return 0.8 * double(job.tracks_done.load(std::memory_order_relaxed)) /
               double(job.tracks_total.load(std::memory_order_relaxed));
    }
    return stage == Finalizing::Written ? 1.0 : 0.9;
}

void AxisMocapRecorder::wait_for_saves() {
    poll_finalizing(true);
}

int64_t AxisMocapRecorder::get_take_memory() const {
    return int64_t(recorder.memory_bytes() + source_recorder.memory_bytes());
}

// Worker thread (the job's second stage): the performer's skeleton (the hierarchy the stream used)
// or the rig's, through the exporter `axis-mocap bvh` uses (the same frame rules). Reports go to
// the job; the main thread shows them (take_written).
void AxisMocapRecorder::write_take_bvh(Finalizing& p_job) {
    const Ref<FileAccess> file = FileAccess::open(p_job.bvh_path, FileAccess::WRITE);
    if (file.is_null()) {
        p_job.bvh_error = "could not write " + p_job.bvh_path + " (error " +
                          String::num_int64(int64_t(FileAccess::get_open_error())) + ")";
        return;
    }
    FileAccessBvhOutput output(file);
    axis::BvhExportReport report;
    std::string error;
    const axis::TakeRecorder& take = p_job.bvh_on_rig ? p_job.recorder : p_job.source_recorder;
    const bool written = take.export_bvh(output, 0, &report, &error);
    file->close();
    if (!written) {
        p_job.bvh_error = "BVH export of " + p_job.bvh_path + " failed: " + to_godot(error);
        return;
    }
    // Missing frames are the take's dropped frames (get_dropped_frames()); the rest is news.
    if (report.breaks > 0 || report.held_values > 0 || report.repeated > 0) {
        p_job.bvh_warning = to_godot(report.describe());
    }
}

void AxisMocapRecorder::_notification(int p_what) {
    if (p_what == NOTIFICATION_INTERNAL_PROCESS) {
        pull_stream();
        poll_finalizing(false);
        if (!recording && finalizing.empty()) {
            set_process_internal(false);
        }
        return;
    }
    if (p_what == NOTIFICATION_ENTER_TREE) {
        update_configuration_warnings(); // node paths resolve only inside the tree
    }
    if (p_what == NOTIFICATION_EXIT_TREE && recording) {
        // Leaving the scene (or closing the editor) ends the take; what was recorded is kept.
        stop();
    }
    if (p_what == NOTIFICATION_PREDELETE) {
        // Nothing recorded is lost when the node goes: the takes still on their way finish here.
        if (recording || recorder.frame_count() > 0) {
            stop();
        }
        poll_finalizing(true);
    }
}

void AxisMocapRecorder::_bind_methods() {
    // The Scene dock calls the virtual; this makes the same list readable from scripts and tests.
    AXIS_BIND_METHOD(get_configuration_warnings);
    AXIS_BIND_STATIC_METHOD(free_take_name, "library", "name");
    AXIS_BIND_METHOD_DEFVAL(start, ("take_name"), DEFVAL(String()));
    AXIS_BIND_METHODS(stop, is_recording, get_recorded_frames, get_recorded_length, get_dropped_frames,
                      get_last_bvh_path, get_finalizing_takes, get_finalize_progress, wait_for_saves,
                      get_take_memory);

    AXIS_BIND_PROPERTY_NODE_PATH(modifier, "path", "AxisMocapModifier3D");
    AXIS_BIND_PROPERTY_NODE_PATH(animation_player, "path", "AnimationPlayer");
    AXIS_BIND_PROPERTY(STRING, library_path, "path", PROPERTY_HINT_SAVE_FILE, "*.res,*.tres");
    AXIS_BIND_PROPERTY(STRING, library_name, "name");
    AXIS_BIND_PROPERTY(STRING, take_name, "name");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, rotation_tolerance_deg, "degrees", "0,5,0.001,or_greater,degrees");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, position_tolerance_m, "metres", "0,0.05,0.0001,or_greater,suffix:m");
    AXIS_BIND_PROPERTY(BOOL, export_bvh, "enabled");
    AXIS_BIND_PROPERTY(BOOL, bvh_on_rig, "enabled");

    AXIS_ADD_SIGNAL(recording_started, AXIS_ARG(STRING, "take_name"));
    AXIS_ADD_SIGNAL(recording_stopped, AXIS_ARG(STRING, "take_name"),
                    PropertyInfo(Variant::OBJECT, "animation", PROPERTY_HINT_RESOURCE_TYPE, "Animation"));
    AXIS_ADD_SIGNAL(take_saved, AXIS_ARG(STRING, "path"));
    AXIS_ADD_SIGNAL(take_save_failed, AXIS_ARG(STRING, "path"), AXIS_ARG(STRING, "reason"));
}
