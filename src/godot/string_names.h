// The StringNames the extension hands to the engine again and again (every signal name, the XR
// trackers' pose name), made once when the extension loads rather than from a C string at each
// emit_signal(), as LimboAI's LimboStringNames does. A namespace-scope `static StringName` cannot
// be used: it would be built before Godot has handed over its interface, and destroyed after.
#pragma once

#include <godot_cpp/variant/string_name.hpp>

namespace godot {

class AxisStringNames {
  public:
    // Called by register_types before the classes are registered, and after they are gone.
    static void create();
    static void destroy();
    static const AxisStringNames& get() { return *singleton; }

    // AxisMocapReceiver
    const StringName connected = "connected";
    const StringName disconnected = "disconnected";
    const StringName avatar_added = "avatar_added";
    const StringName avatar_lost = "avatar_lost";
    const StringName calc_frame_received = "calc_frame_received";
    const StringName error_occurred = "error_occurred";
    const StringName command_replied = "command_replied";
    const StringName calibration_progress = "calibration_progress";
    const StringName axis_recording_changed = "axis_recording_changed";
    // AxisMocapModifier3D
    const StringName pose_applied = "pose_applied";
    // AxisMocapRecorder
    const StringName recording_started = "recording_started";
    const StringName recording_stopped = "recording_stopped";
    const StringName take_saved = "take_saved";
    const StringName take_save_failed = "take_save_failed";
    // Resource's own signal (MocapSkeleton, watched by the modifier).
    const StringName changed = "changed";
    // The XRPose every tracker publishes, which XRNode3D follows.
    const StringName default_pose = "default";

  private:
    static AxisStringNames* singleton;
};

} // namespace godot

// One of the names above: AXIS_NAME(pose_applied).
#define AXIS_NAME(m_name) (::godot::AxisStringNames::get().m_name)
