// AxisMocapReceiver's remote control of Axis Studio: commands out through the core Receiver,
// replies back as signals on the main thread (protocol.md §14, docs/remote_control.md).
#include "axis_mocap_receiver.h"

#include "godot_conversions.h"

#include <algorithm>
#include <cmath>
#include <godot_cpp/classes/dir_access.hpp>
#include <godot_cpp/classes/project_settings.hpp>
#include <godot_cpp/core/class_db.hpp>

using namespace godot;
using axis_godot::to_godot;

void AxisMocapReceiver::apply_remote_config(axis::ReceiverConfig& r_config) const {
    r_config.command_host = axis_godot::to_std(command_host);
    r_config.command_port = uint16_t(std::clamp(command_port, 0, 65535));
    r_config.command_timeout_ms = int(std::clamp(std::lround(command_timeout * 1000.0), 1L, 3600000L));
    // The in-process simulator records its takes under user:// rather than the working folder.
    r_config.sim.prop = simulator_prop;
    if (r_config.transport == axis::Transport::Simulated) {
        const String takes = ProjectSettings::get_singleton()->globalize_path("user://axis_simulator_takes");
        DirAccess::make_dir_recursive_absolute(takes);
        r_config.sim.commands.take_dir = axis_godot::to_std(takes);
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
                emit_signal("axis_recording_changed", axis_recording, to_godot(ev.take_name), path);
            }
            continue;
        }
        const int64_t id = int64_t(ev.id);
        if (ev.stage == axis::RemoteStage::Progress) {
            PackedStringArray poses;
            for (const std::string& p : ev.poses) {
                poses.push_back(to_godot(p));
            }
            emit_signal("calibration_progress", id, poses, to_godot(ev.pose), to_godot(ev.extra_type),
                        int64_t(ev.value));
        }
        emit_signal("command_replied", id, to_godot(ev.command), to_godot(axis::to_string(ev.stage)),
                    int64_t(ev.code), to_godot(ev.message));
    }
}

void AxisMocapReceiver::bind_remote_methods() {
    bind_prop_methods();
    ClassDB::bind_method(D_METHOD("set_command_host", "host"), &AxisMocapReceiver::set_command_host);
    ClassDB::bind_method(D_METHOD("get_command_host"), &AxisMocapReceiver::get_command_host);
    ClassDB::bind_method(D_METHOD("set_command_port", "port"), &AxisMocapReceiver::set_command_port);
    ClassDB::bind_method(D_METHOD("get_command_port"), &AxisMocapReceiver::get_command_port);
    ClassDB::bind_method(D_METHOD("set_command_timeout", "seconds"), &AxisMocapReceiver::set_command_timeout);
    ClassDB::bind_method(D_METHOD("get_command_timeout"), &AxisMocapReceiver::get_command_timeout);
    ClassDB::bind_method(D_METHOD("zero_position", "avatar"), &AxisMocapReceiver::zero_position, DEFVAL(""));
    ClassDB::bind_method(D_METHOD("calibrate", "avatar", "manual"), &AxisMocapReceiver::calibrate, DEFVAL(""),
                         DEFVAL(false));
    ClassDB::bind_method(D_METHOD("start_capture"), &AxisMocapReceiver::start_capture);
    ClassDB::bind_method(D_METHOD("stop_capture"), &AxisMocapReceiver::stop_capture);
    ClassDB::bind_method(D_METHOD("start_recording", "take_name"), &AxisMocapReceiver::start_recording,
                         DEFVAL(""));
    ClassDB::bind_method(D_METHOD("stop_recording"), &AxisMocapReceiver::stop_recording);
    ClassDB::bind_method(D_METHOD("resume_original_posture", "avatar"),
                         &AxisMocapReceiver::resume_original_posture, DEFVAL(""));
    ClassDB::bind_method(D_METHOD("is_axis_recording"), &AxisMocapReceiver::is_axis_recording);

    ADD_GROUP("Remote Control", "command_");
    ADD_PROPERTY(PropertyInfo(Variant::STRING, "command_host"), "set_command_host", "get_command_host");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "command_port", PROPERTY_HINT_RANGE, "0,65535"),
                 "set_command_port", "get_command_port");
    ADD_PROPERTY(
        PropertyInfo(Variant::FLOAT, "command_timeout", PROPERTY_HINT_RANGE, "0.05,600,0.01,suffix:s"),
        "set_command_timeout", "get_command_timeout");
    ADD_GROUP("", "");

    ADD_SIGNAL(MethodInfo("command_replied", PropertyInfo(Variant::INT, "id"),
                          PropertyInfo(Variant::STRING, "command"), PropertyInfo(Variant::STRING, "stage"),
                          PropertyInfo(Variant::INT, "code"), PropertyInfo(Variant::STRING, "message")));
    ADD_SIGNAL(MethodInfo("calibration_progress", PropertyInfo(Variant::INT, "id"),
                          PropertyInfo(Variant::PACKED_STRING_ARRAY, "poses"),
                          PropertyInfo(Variant::STRING, "pose"), PropertyInfo(Variant::STRING, "step"),
                          PropertyInfo(Variant::INT, "value")));
    ADD_SIGNAL(MethodInfo("axis_recording_changed", PropertyInfo(Variant::BOOL, "recording"),
                          PropertyInfo(Variant::STRING, "take_name"), PropertyInfo(Variant::STRING, "path")));
}
