// AxisMocapReceiver's remote control of Axis Studio: commands out through the core Receiver,
// replies back as signals on the main thread (protocol.md §14, docs/remote_control.md).
#include "axis_mocap_receiver.h"

#include "bind_macros.h"
#include "godot_conversions.h"

#include <algorithm>
#include <cmath>
#include <godot_cpp/classes/dir_access.hpp>
#include <godot_cpp/classes/project_settings.hpp>
#include <godot_cpp/core/class_db.hpp>

using namespace godot;
using axis_godot::range_hint;
using axis_godot::to_godot;

void AxisMocapReceiver::apply_remote_config(axis::ReceiverConfig& r_config,
                                            axis::SimulatorConfig& r_sim) const {
    r_config.command_host = axis_godot::to_std(command_host);
    r_config.command_port = uint16_t(command_port);
    r_config.command_timeout_ms = int(std::lround(command_timeout * 1000.0)); // the core clamps it
    // The in-process simulator records its takes under user:// rather than the working folder.
    r_sim.prop = simulator_prop;
    if (r_config.transport == axis::Transport::Simulated) {
        const String takes = ProjectSettings::get_singleton()->globalize_path("user://axis_simulator_takes");
        DirAccess::make_dir_recursive_absolute(takes);
        r_sim.commands.take_dir = axis_godot::to_std(takes);
    }
}

std::string AxisMocapReceiver::remote_avatar_name(const Variant& p_avatar) const {
    if (p_avatar.get_type() == Variant::INT) {
        axis::AvatarInfo info;
        const int64_t index = p_avatar;
        if (index >= 0 && receiver->avatar(uint32_t(index), info)) {
            return std::string(info.name.view());
        }
        return std::string(); // unknown index: the command goes to every avatar, like Axis Studio's default
    }
    return axis_godot::to_std(String(p_avatar));
}

int64_t AxisMocapReceiver::send_remote(const axis::RemoteRequest& p_request) {
    return int64_t(receiver->send_command(p_request));
}

int64_t AxisMocapReceiver::zero_position(const Variant& p_avatar) {
    axis::RemoteRequest r;
    r.command = std::string(axis::remote_command::kZeroPosition);
    r.avatar_name = remote_avatar_name(p_avatar);
    return send_remote(r);
}

int64_t AxisMocapReceiver::calibrate(const Variant& p_avatar, bool p_manual) {
    axis::RemoteRequest r;
    r.command = std::string(axis::remote_command::kCalibrateMotion);
    r.avatar_name = remote_avatar_name(p_avatar);
    r.params.push_back({"RunModel", p_manual ? "Manual" : "Auto"});
    return send_remote(r);
}

int64_t AxisMocapReceiver::start_capture() {
    axis::RemoteRequest r;
    r.command = std::string(axis::remote_command::kStartCapture);
    return send_remote(r);
}

int64_t AxisMocapReceiver::stop_capture() {
    axis::RemoteRequest r;
    r.command = std::string(axis::remote_command::kStopCapture);
    r.params.push_back({"ExtraFlag", "Hibernate"});
    return send_remote(r);
}

int64_t AxisMocapReceiver::start_recording(const String& p_take_name) {
    axis::RemoteRequest r;
    r.command = std::string(axis::remote_command::kStartRecording);
    if (!p_take_name.is_empty()) {
        r.params.push_back({"TakeName", axis_godot::to_std(p_take_name)});
    }
    return send_remote(r);
}

int64_t AxisMocapReceiver::stop_recording() {
    axis::RemoteRequest r;
    r.command = std::string(axis::remote_command::kStopRecording);
    return send_remote(r);
}

int64_t AxisMocapReceiver::resume_original_posture(const Variant& p_avatar) {
    axis::RemoteRequest r;
    r.command = std::string(axis::remote_command::kResumeOriginalPosture);
    r.avatar_name = remote_avatar_name(p_avatar);
    return send_remote(r);
}

void AxisMocapReceiver::drain_command_events() {
    axis::RemoteEvent ev;
    while (receiver->poll_command_event(ev)) {
        if (ev.stage == axis::RemoteStage::Notify) {
            const bool started = ev.notify == "RecordStarted";
            const bool stopped = ev.notify == "RecordStoped" || ev.notify == "RecordFinished";
            if ((started && !axis_recording) || (stopped && axis_recording)) {
                axis_recording = started;
                String path = to_godot(ev.take_dir);
                if (!path.is_empty()) {
                    path += "/";
                }
                path += to_godot(ev.take_name);
                if (!ev.suffix.empty()) {
                    path += "." + to_godot(ev.suffix);
                }
                emit_signal(AXIS_NAME(axis_recording_changed), axis_recording, to_godot(ev.take_name), path);
            }
            continue;
        }
        const int64_t id = int64_t(ev.id);
        if (ev.stage == axis::RemoteStage::Progress) {
            PackedStringArray poses;
            for (const std::string& p : ev.poses) {
                poses.push_back(to_godot(p));
            }
            emit_signal(AXIS_NAME(calibration_progress), id, poses, to_godot(ev.pose),
                        to_godot(ev.extra_type), int64_t(ev.value));
        }
        emit_signal(AXIS_NAME(command_replied), id, to_godot(ev.command), to_godot(axis::to_string(ev.stage)),
                    int64_t(ev.code), to_godot(ev.message));
    }
}

void AxisMocapReceiver::bind_remote_methods() {
    bind_prop_methods();
    AXIS_BIND_METHOD_DEFVAL(zero_position, ("avatar"), DEFVAL(""));
    AXIS_BIND_METHOD_DEFVAL(calibrate, ("avatar", "manual"), DEFVAL(""), DEFVAL(false));
    AXIS_BIND_METHODS(start_capture, stop_capture, stop_recording, is_axis_recording);
    AXIS_BIND_METHOD_DEFVAL(start_recording, ("take_name"), DEFVAL(""));
    AXIS_BIND_METHOD_DEFVAL(resume_original_posture, ("avatar"), DEFVAL(""));

    ADD_GROUP("Remote Control", "command_");
    AXIS_BIND_PROPERTY(STRING, command_host, "host");
    AXIS_BIND_PROPERTY_RANGE(INT, command_port, "port", "0,65535");
    AXIS_BIND_PROPERTY_RANGE(FLOAT, command_timeout, "seconds",
                             range_hint(axis::kMinCommandTimeoutMs / 1000.0,
                                        axis::kMaxCommandTimeoutMs / 1000.0, "0.01,suffix:s"));
    ADD_GROUP("", "");

    AXIS_ADD_SIGNAL(command_replied, AXIS_ARG(INT, "id"), AXIS_ARG(STRING, "command"),
                    AXIS_ARG(STRING, "stage"), AXIS_ARG(INT, "code"), AXIS_ARG(STRING, "message"));
    AXIS_ADD_SIGNAL(calibration_progress, AXIS_ARG(INT, "id"), AXIS_ARG(PACKED_STRING_ARRAY, "poses"),
                    AXIS_ARG(STRING, "pose"), AXIS_ARG(STRING, "step"), AXIS_ARG(INT, "value"));
    AXIS_ADD_SIGNAL(axis_recording_changed, AXIS_ARG(BOOL, "recording"), AXIS_ARG(STRING, "take_name"),
                    AXIS_ARG(STRING, "path"));
}
