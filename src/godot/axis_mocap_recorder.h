// AxisMocapRecorder: records what an AxisMocapModifier3D writes into an Animation (rotation-3D
// and position-3D tracks, key-reduced by the core as frames arrive) and saves it in an
// AnimationLibrary. stop() hands the take to a worker thread (the last keys, the Animation, the
// file); the main thread only adds the finished Animation to the library, so a long take never
// freezes the game or the editor, and the next take may start at once.
#pragma once

#include "axis_mocap_modifier_3d.h"
#include "configuration_warnings.h"
#include "core/record/take_recorder.h"

#include <godot_cpp/classes/animation.hpp>
#include <godot_cpp/classes/animation_library.hpp>
#include <godot_cpp/classes/animation_player.hpp>
#include <godot_cpp/classes/node.hpp>
#include <godot_cpp/variant/node_path.hpp>

#include <memory>
#include <vector>

namespace godot {

class AxisMocapRecorder : public Node {
    GDCLASS(AxisMocapRecorder, Node)

  public:
    void set_modifier(const NodePath& p_path);
    NodePath get_modifier() const { return modifier_path; }
    void set_animation_player(const NodePath& p_path);
    NodePath get_animation_player() const { return animation_player_path; }
    void set_library_path(const String& p_path) { library_path = p_path; }
    String get_library_path() const { return library_path; }
    void set_library_name(const String& p_name) { library_name = p_name; }
    String get_library_name() const { return library_name; }
    void set_take_name(const String& p_name) { take_name = p_name; }
    String get_take_name() const { return take_name; }
    void set_rotation_tolerance_deg(double p_degrees) {
        rotation_tolerance_deg = p_degrees < 0 ? 0 : p_degrees;
    }
    double get_rotation_tolerance_deg() const { return rotation_tolerance_deg; }
    void set_position_tolerance_m(double p_metres) { position_tolerance_m = p_metres < 0 ? 0 : p_metres; }
    double get_position_tolerance_m() const { return position_tolerance_m; }

    void set_export_bvh(bool p_enabled) { export_bvh = p_enabled; }
    bool get_export_bvh() const { return export_bvh; }
    void set_bvh_on_rig(bool p_enabled) { bvh_on_rig = p_enabled; }
    bool get_bvh_on_rig() const { return bvh_on_rig; }

    bool start(const String& p_take_name = String());
    // Main thread. Ends the take at once; recording_stopped(name, animation) and take_saved(path) /
    // take_save_failed(path, reason) follow when the worker is done. False when not recording.
    bool stop();
    bool is_recording() const { return recording; }
    // Names of the stopped takes still being finalised (keys, Animation, file), oldest first.
    PackedStringArray get_finalizing_takes() const;
    // 0..1: how far the oldest take being finalised is (1 when none is).
    double get_finalize_progress() const;
    // Main thread: finishes every take being finalised before returning (blocks; for teardown and
    // scripts that must have the file now).
    void wait_for_saves();
    // Heap bytes the current take holds (reduced keys, reduction windows, kept BVH frames).
    int64_t get_take_memory() const;
    // Stream frames in the current take, or in the one just stopped.
    int get_recorded_frames() const { return recording ? recorder.frame_count() : stopped_frames; }
    double get_recorded_length() const { return last_time; }
    int get_dropped_frames() const { return recording ? int(dropped_frames()) : stopped_dropped; }
    String get_last_bvh_path() const { return last_bvh_path; }

    AXIS_CONFIGURATION_WARNINGS(recorder_warnings)

    AxisMocapRecorder();
    ~AxisMocapRecorder() override;

  protected:
    static void _bind_methods();
    void _notification(int p_what);

  private:
    // Takes every stream frame the receiver queued for this take since the last call.
    void pull_stream();
    void end_tap();
    uint64_t dropped_frames() const;
    struct Finalizing; // a stopped take on its way to the file (axis_mocap_recorder.cpp)
    static void write_take_bvh(Finalizing& p_job); // worker thread
    // Main thread: moves finished worker stages on (the library, the signals); `p_wait` joins
    // the workers first instead of leaving running ones for the next call.
    void poll_finalizing(bool p_wait);
    void take_built(Finalizing& p_job);
    void take_written(Finalizing& p_job);

  public:
    // The name a take gets in `p_library`: `p_name` when free, else p_name_2, p_name_3...; an
    // empty `p_name` picks the first free take_001, take_002... One rule for the recorder and the
    // editor's panel, which proposes the name before recording.
    static String free_take_name(const Ref<AnimationLibrary>& p_library, const String& p_name);

  private:
    AxisMocapModifier3D* find_modifier() const;
    AnimationPlayer* find_player() const;

    NodePath modifier_path;
    NodePath animation_player_path;
    String library_path = "res://mocap_takes.res";
    String library_name = "mocap";
    String take_name = "take";
    double rotation_tolerance_deg = 0.1;
    double position_tolerance_m = 0.0005;

    bool export_bvh = false;
    bool bvh_on_rig = false;

    bool recording = false;
    String current_take;
    ObjectID recorded_modifier;
    ObjectID recorded_receiver;
    int tap = -1; // the receiver's stream tap of this take
    uint64_t recorded_setup = 0;
    NodePath skeleton_path; // relative to the animation root, captured at start()
    axis::TakeRecorder recorder;
    axis::TakeRecorder source_recorder; // the performer's own motion, for the BVH export
    axis::AppliedPose applied;
    Dictionary first_timecode;
    uint32_t first_frame_index = 0;
    double first_time = -1.0;
    double last_time = 0.0;
    int stopped_frames = 0;
    int stopped_dropped = 0;
    String last_bvh_path;
    std::vector<std::unique_ptr<Finalizing>> finalizing; // oldest first
};

} // namespace godot
