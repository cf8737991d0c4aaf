#include "axis_mocap_receiver.h"

#include "core/net/frame_info.h"
#include "core/protocol/bone_table.h"
#include "godot_conversions.h"

#include <algorithm>
#include <cmath>
#include <godot_cpp/classes/engine.hpp>
#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/variant/packed_int32_array.hpp>
#include <godot_cpp/variant/packed_vector3_array.hpp>
#include <godot_cpp/variant/packed_vector4_array.hpp>
#include <godot_cpp/variant/utility_functions.hpp>
#include <string>

using namespace godot;
using axis_godot::to_godot;

namespace {

axis::SkeletonKind core_kind(AxisMocapReceiver::SkeletonKind kind) {
    return kind == AxisMocapReceiver::SKELETON_AXIS_NEURON ? axis::SkeletonKind::AxisNeuron
                                                           : axis::SkeletonKind::AxisStudio;
}

} // namespace

AxisMocapReceiver::AxisMocapReceiver() : receiver(std::make_unique<axis::Receiver>()) {
    refresh_source_skeleton();
}

AxisMocapReceiver::~AxisMocapReceiver() {
    stop();
}

void AxisMocapReceiver::refresh_source_skeleton() {
    feed.set_skeleton(
        axis::SourceSkeleton::standard(core_kind(skeleton_kind), axis::RotationOrder(int(rotation_order))));
}

void AxisMocapReceiver::restart_if_running() {
    if (is_running()) {
        stop();
        start();
    }
}

void AxisMocapReceiver::set_host(const String& p_host) {
    if (host == p_host) {
        return;
    }
    host = p_host;
    restart_if_running();
    update_configuration_warnings();
}

void AxisMocapReceiver::set_port(int p_port) {
    p_port = std::clamp(p_port, 0, 65535);
    if (port == p_port) {
        return;
    }
    port = p_port;
    restart_if_running();
    update_configuration_warnings();
}

void AxisMocapReceiver::set_transport(Transport p_transport) {
    if (transport == p_transport) {
        return;
    }
    transport = p_transport;
    restart_if_running();
    update_configuration_warnings();
}

void AxisMocapReceiver::set_reconnect_interval(double p_seconds) {
    reconnect_interval = std::max(0.02, p_seconds);
}

void AxisMocapReceiver::set_stale_timeout(double p_seconds) {
    stale_timeout = std::max(0.05, p_seconds);
}

void AxisMocapReceiver::set_rotation_order(RotationOrder p_order) {
    if (rotation_order == p_order) {
        return;
    }
    rotation_order = p_order;
    refresh_source_skeleton();
    restart_if_running(); // the simulator encodes in this order too
}

void AxisMocapReceiver::set_skeleton_kind(SkeletonKind p_kind) {
    if (skeleton_kind == p_kind) {
        return;
    }
    skeleton_kind = p_kind;
    refresh_source_skeleton();
}

void AxisMocapReceiver::set_publish_xr_trackers(bool p_publish) {
    if (publish_xr_trackers == p_publish) {
        return;
    }
    publish_xr_trackers = p_publish;
    republish_xr_trackers();
}

void AxisMocapReceiver::set_xr_tracker_prefix(const String& p_prefix) {
    if (xr_tracker_prefix == p_prefix) {
        return;
    }
    xr_tracker_prefix = p_prefix;
    republish_xr_trackers();
}

void AxisMocapReceiver::republish_xr_trackers() {
    xr_publisher.remove_all();
    xr_publisher.set_prefix(xr_tracker_prefix);
    if (!publish_xr_trackers || !receiver->running()) {
        return;
    }
    receiver->avatars(scratch_avatars);
    for (const axis::AvatarInfo& avatar : scratch_avatars) {
        if (avatar.active) {
            xr_publisher.add_avatar(avatar.avatar_index, to_godot(avatar.name.view()));
        }
    }
}

String AxisMocapReceiver::get_xr_tracker_name(int p_avatar, XrTracker p_tracker) const {
    if (p_avatar < 0) {
        return String();
    }
    return xr_publisher.tracker_name(uint32_t(p_avatar), AxisMocapXrPublisher::Tracker(p_tracker));
}

void AxisMocapReceiver::set_simulate(bool p_simulate) {
    if (simulate == p_simulate) {
        return;
    }
    simulate = p_simulate;
    restart_if_running();
    update_configuration_warnings();
}

void AxisMocapReceiver::set_simulator_avatars(int p_count) {
    p_count = std::clamp(p_count, 1, 32);
    if (simulator_avatars == p_count) {
        return;
    }
    simulator_avatars = p_count;
    if (simulate) {
        restart_if_running();
    }
}

void AxisMocapReceiver::set_simulator_rate(int p_rate) {
    p_rate = std::clamp(p_rate, 1, 1000);
    if (simulator_rate == p_rate) {
        return;
    }
    simulator_rate = p_rate;
    if (simulate) {
        restart_if_running();
    }
}

void AxisMocapReceiver::set_simulator_packets(SimulatorPackets p_packets) {
    if (simulator_packets == p_packets) {
        return;
    }
    simulator_packets = p_packets;
    if (simulate) {
        restart_if_running();
    }
}

bool AxisMocapReceiver::start() {
    if (receiver->running()) {
        return true;
    }
    axis::ReceiverConfig config;
    config.transport = simulate ? axis::Transport::Simulated
                                : (transport == TRANSPORT_UDP ? axis::Transport::Udp : axis::Transport::Tcp);
    config.host = axis_godot::to_std(host);
    config.port = uint16_t(port);
    const int interval_ms = int(std::lround(reconnect_interval * 1000.0));
    config.reconnect_max_ms = std::max(20, interval_ms);
    config.reconnect_min_ms = std::min(config.reconnect_min_ms, config.reconnect_max_ms);
    config.stale_timeout_ms = int(std::lround(stale_timeout * 1000.0));
    config.sim.avatar_count = simulator_avatars;
    config.sim.rate_hz = simulator_rate;
    config.sim.rotation_order = axis::RotationOrder(int(rotation_order));
    // Recorders read every frame from here (through the feed's taps); drained every process.
    config.enable_record_queue = true;
    config.sim.kind = simulator_packets == SIMULATOR_PACKETS_CALC         ? axis::SimPacketKind::Calc
                      : simulator_packets == SIMULATOR_PACKETS_BVH_STRING ? axis::SimPacketKind::String
                                                                          : axis::SimPacketKind::BvhB;
    apply_remote_config(config);
    config.sim.with_calc = simulator_packets == SIMULATOR_PACKETS_BVH_AND_CALC;

    // A fresh core receiver per start: avatars, mailboxes and stats describe this session only.
    receiver = std::make_unique<axis::Receiver>();
    feed.clear(); // sequences restart with the new session
    calc_sequence.clear();
    was_connected = false;
    std::string error;
    if (!receiver->start(config, &error)) {
        const String message = "AxisMocapReceiver: " + to_godot(error);
        UtilityFunctions::push_warning(message);
        emit_signal("error_occurred", message);
        return false;
    }
    set_process(true);
    return true;
}

void AxisMocapReceiver::stop() {
    if (!receiver->running()) {
        return;
    }
    receiver->stop();
    // Events queued before the join (the final Disconnected, lost avatars) still reach the signals.
    if (is_inside_tree()) {
        drain_events();
    }
    if (was_connected) {
        was_connected = false;
        emit_signal("disconnected", String("stopped"));
    }
    xr_publisher.remove_all();
}

bool AxisMocapReceiver::is_running() const {
    return receiver->running();
}

bool AxisMocapReceiver::is_source_connected() const {
    return receiver->connected();
}

void AxisMocapReceiver::_notification(int p_what) {
    switch (p_what) {
    case NOTIFICATION_ENTER_TREE:
        if (autostart) {
            start();
        }
        set_process(true);
        break;
    case NOTIFICATION_PROCESS:
        drain_events();
        feed.drain(*receiver); // keeps the record queue short whether or not anybody records
        if (publish_xr_trackers) {
            // Half the stale timeout: the trackers say "no data" before the avatar is dropped.
            xr_publisher.update(*this, stale_timeout * 0.5);
        }
        if (emit_calc_frames) {
            poll_calc_frames();
        }
        break;
    case NOTIFICATION_EXIT_TREE:
        stop();
        break;
    case NOTIFICATION_PREDELETE:
        receiver->stop();
        xr_publisher.remove_all();
        break;
    default:
        break;
    }
}

void AxisMocapReceiver::drain_events() {
    drain_command_events();
    axis::ReceiverEvent event;
    while (receiver->poll_event(event)) {
        switch (event.type) {
        case axis::ReceiverEventType::Connected:
            was_connected = true;
            emit_signal("connected");
            break;
        case axis::ReceiverEventType::Disconnected:
            was_connected = false;
            emit_signal("disconnected", to_godot(event.message_view()));
            break;
        case axis::ReceiverEventType::AvatarAdded:
            if (publish_xr_trackers) {
                xr_publisher.add_avatar(event.avatar_index, to_godot(event.avatar_name.view()));
            }
            emit_signal("avatar_added", int64_t(event.avatar_index), to_godot(event.avatar_name.view()));
            break;
        case axis::ReceiverEventType::AvatarLost:
            xr_publisher.remove_avatar(event.avatar_index);
            emit_signal("avatar_lost", int64_t(event.avatar_index), to_godot(event.avatar_name.view()));
            break;
        case axis::ReceiverEventType::Error:
            emit_signal("error_occurred", to_godot(event.message_view()));
            break;
        }
    }
}

void AxisMocapReceiver::poll_calc_frames() {
    receiver->avatars(scratch_avatars);
    for (const axis::AvatarInfo& avatar : scratch_avatars) {
        axis::FrameInfo info;
        if (!receiver->latest_calc(avatar.avatar_index, scratch_calc, &info)) {
            continue;
        }
        if (calc_sequence.size() <= avatar.avatar_index) {
            calc_sequence.resize(avatar.avatar_index + 1, 0);
        }
        if (calc_sequence[avatar.avatar_index] != info.sequence) {
            calc_sequence[avatar.avatar_index] = info.sequence;
            emit_signal("calc_frame_received", int64_t(avatar.avatar_index));
        }
    }
}

int64_t AxisMocapReceiver::resolve_avatar(int p_index, const String& p_name) const {
    if (p_name.is_empty()) {
        return p_index;
    }
    return receiver->find_avatar(axis_godot::to_std(p_name));
}

const axis::PerformerFrame* AxisMocapReceiver::shared_frame(int64_t p_avatar) const {
    return feed.latest(*receiver, p_avatar);
}

const axis::SourcePose* AxisMocapReceiver::shared_pose(int p_avatar_index, uint64_t* r_sequence) const {
    const axis::PerformerFrame* frame = shared_frame(p_avatar_index);
    if (frame == nullptr) {
        return nullptr;
    }
    if (r_sequence) {
        *r_sequence = frame->sequence;
    }
    return &frame->pose;
}

int AxisMocapReceiver::open_stream_tap(int64_t p_avatar) {
    ERR_FAIL_COND_V_MSG(p_avatar < 0, -1, "AxisMocapReceiver: no such avatar.");
    feed.drain(*receiver); // frames queued before the tap opened belong to nobody
    return feed.open_tap(uint32_t(p_avatar));
}

void AxisMocapReceiver::close_stream_tap(int p_tap) {
    feed.close_tap(p_tap);
}

const axis::PerformerFrame* AxisMocapReceiver::next_stream_frame(int p_tap) {
    feed.drain(*receiver);
    return feed.next(p_tap);
}

TypedArray<Dictionary> AxisMocapReceiver::get_avatars() const {
    TypedArray<Dictionary> result;
    receiver->avatars(scratch_avatars);
    const int64_t now = axis::monotonic_ns();
    for (const axis::AvatarInfo& avatar : scratch_avatars) {
        Dictionary entry;
        entry["index"] = int64_t(avatar.avatar_index);
        entry["name"] = to_godot(avatar.name.view());
        entry["active"] = avatar.active;
        entry["fps"] = avatar.stats.fps;
        entry["frames"] = int64_t(avatar.stats.frames);
        entry["frames_missing"] = int64_t(avatar.stats.frames_missing);
        entry["latency_ms"] =
            avatar.stats.last_receive_ns > 0 ? double(now - avatar.stats.last_receive_ns) / 1e6 : -1.0;
        entry["jitter_ms"] = avatar.stats.jitter_ms;
        entry["last_frame_index"] = int64_t(avatar.stats.last_frame_index);
        result.push_back(entry);
    }
    return result;
}

Transform3D AxisMocapReceiver::get_bone_transform(int p_avatar, int p_bone) const {
    ERR_FAIL_INDEX_V(p_bone, axis::kBoneCount, Transform3D());
    const axis::SourcePose* pose = shared_pose(p_avatar);
    if (pose == nullptr) {
        return Transform3D();
    }
    return Transform3D(Basis(to_godot(pose->local_rotation[p_bone])), to_godot(pose->local_position[p_bone]));
}

Transform3D AxisMocapReceiver::get_bone_global_transform(int p_avatar, int p_bone) const {
    ERR_FAIL_INDEX_V(p_bone, axis::kBoneCount, Transform3D());
    const axis::SourcePose* pose = shared_pose(p_avatar);
    if (pose == nullptr) {
        return Transform3D();
    }
    return Transform3D(Basis(to_godot(pose->global_rotation[p_bone])),
                       to_godot(pose->global_position[p_bone]));
}

Dictionary AxisMocapReceiver::get_calc_frame(int p_avatar) const {
    Dictionary result;
    if (p_avatar < 0) {
        return result;
    }
    PackedVector4Array sensor_quat, bone_quat;
    PackedVector3Array gyro, accel, velocity, position;
    PackedInt32Array lost;
    axis::FrameInfo info;
    if (receiver->latest_calc(uint32_t(p_avatar), scratch_calc, &info)) {
        const int count = scratch_calc.body_count;
        for (int i = 0; i < count; ++i) {
            const axis::CalcBodyPart& part = scratch_calc.parts[i];
            sensor_quat.push_back(to_godot(part.sensor_quat));
            bone_quat.push_back(to_godot(part.bone_quat));
            gyro.push_back(to_godot(part.gyro));
            accel.push_back(to_godot(part.accel));
            velocity.push_back(to_godot(part.velocity));
            position.push_back(to_godot(part.position));
            lost.push_back(int32_t(part.lost));
        }
        result["frame_index"] = int64_t(scratch_calc.frame_index);
        result["mask"] = int64_t(scratch_calc.mask);
    } else {
        axis::LegacyCalcFrame legacy;
        if (!receiver->latest_calc_legacy(uint32_t(p_avatar), legacy, &info)) {
            return result;
        }
        for (int i = 0; i < legacy.bone_count; ++i) {
            const axis::LegacyCalcBone& bone = legacy.bones[i];
            const Vector4 xyzw = to_godot(bone.quat_xyzw());
            sensor_quat.push_back(xyzw);
            bone_quat.push_back(xyzw);
            gyro.push_back(to_godot(bone.gyro));
            accel.push_back(to_godot(bone.accel));
            velocity.push_back(to_godot(bone.velocity));
            position.push_back(to_godot(bone.position));
            lost.push_back(0);
        }
        result["frame_index"] = int64_t(legacy.frame_index);
    }
    result["sensor_quat"] = sensor_quat;
    result["bone_quat"] = bone_quat;
    result["gyro"] = gyro;
    result["accel"] = accel;
    result["velocity"] = velocity;
    result["position"] = position;
    result["lost"] = lost;
    return result;
}

Dictionary AxisMocapReceiver::get_timecode(int p_avatar) const {
    Dictionary result;
    if (p_avatar < 0 || !receiver->latest_bvh(uint32_t(p_avatar), scratch_bvh) || !scratch_bvh.timecode) {
        return result;
    }
    const axis::Timecode& tc = *scratch_bvh.timecode;
    result["hour"] = int64_t(tc.hour);
    result["minute"] = int64_t(tc.minute);
    result["second"] = int64_t(tc.second);
    result["frame"] = int64_t(tc.frame);
    result["rate_code"] = int64_t(tc.rate_code);
    return result;
}

Dictionary AxisMocapReceiver::get_stats() const {
    const axis::ReceiverStats stats = receiver->stats();
    Dictionary result;
    result["running"] = receiver->running();
    result["connected"] = receiver->connected();
    result["bytes"] = int64_t(stats.bytes);
    result["frames"] = int64_t(stats.frames);
    result["resyncs"] = int64_t(stats.resyncs);
    result["bytes_skipped"] = int64_t(stats.bytes_skipped);
    result["command_packets"] = int64_t(stats.command_packets);
    result["decode_errors"] = int64_t(stats.decode_errors);
    result["connects"] = int64_t(stats.connects);
    result["disconnects"] = int64_t(stats.disconnects);
    result["record_overflows"] = int64_t(stats.record_overflows);
    result["event_overflows"] = int64_t(stats.event_overflows);
    result["avatars_dropped"] = int64_t(stats.avatars_dropped);
    result["avatar_slots_reused"] = int64_t(stats.avatar_slots_reused);
    result["senders_evicted"] = int64_t(stats.senders_evicted);
    result["thread_cpu_ms"] = double(stats.thread_cpu_ns) / 1e6;
    result["bound_port"] = int64_t(receiver->bound_port());
    result["pose_decodes"] = int64_t(feed.decode_count());
    result["main_thread_pose_decodes"] = int64_t(feed.local_decode_count());
    return result;
}

PackedStringArray AxisMocapReceiver::get_bone_names(SkeletonKind p_kind) {
    PackedStringArray names;
    for (std::string_view name : axis::bone_table(core_kind(p_kind)).names) {
        names.push_back(to_godot(name));
    }
    return names;
}

PackedInt32Array AxisMocapReceiver::get_bone_parents(SkeletonKind p_kind) {
    PackedInt32Array parents;
    for (int parent : axis::bone_table(core_kind(p_kind)).parents) {
        parents.push_back(parent);
    }
    return parents;
}

PackedVector3Array AxisMocapReceiver::get_bone_rest_offsets(SkeletonKind p_kind) {
    PackedVector3Array offsets;
    for (const glm::vec3& offset : axis::SourceSkeleton::standard(core_kind(p_kind)).rest_offsets) {
        offsets.push_back(to_godot(offset));
    }
    return offsets;
}

void AxisMocapReceiver::_bind_methods() {
    // The Scene dock calls the virtual; this makes the same list readable from scripts and tests.
    ClassDB::bind_method(D_METHOD("get_configuration_warnings"),
                         &AxisMocapReceiver::get_configuration_warnings);
    ClassDB::bind_method(D_METHOD("set_host", "host"), &AxisMocapReceiver::set_host);
    ClassDB::bind_method(D_METHOD("get_host"), &AxisMocapReceiver::get_host);
    ClassDB::bind_method(D_METHOD("set_port", "port"), &AxisMocapReceiver::set_port);
    ClassDB::bind_method(D_METHOD("get_port"), &AxisMocapReceiver::get_port);
    ClassDB::bind_method(D_METHOD("set_transport", "transport"), &AxisMocapReceiver::set_transport);
    ClassDB::bind_method(D_METHOD("get_transport"), &AxisMocapReceiver::get_transport);
    ClassDB::bind_method(D_METHOD("set_autostart", "enabled"), &AxisMocapReceiver::set_autostart);
    ClassDB::bind_method(D_METHOD("get_autostart"), &AxisMocapReceiver::get_autostart);
    ClassDB::bind_method(D_METHOD("set_reconnect_interval", "seconds"),
                         &AxisMocapReceiver::set_reconnect_interval);
    ClassDB::bind_method(D_METHOD("get_reconnect_interval"), &AxisMocapReceiver::get_reconnect_interval);
    ClassDB::bind_method(D_METHOD("set_stale_timeout", "seconds"), &AxisMocapReceiver::set_stale_timeout);
    ClassDB::bind_method(D_METHOD("get_stale_timeout"), &AxisMocapReceiver::get_stale_timeout);
    ClassDB::bind_method(D_METHOD("set_rotation_order", "order"), &AxisMocapReceiver::set_rotation_order);
    ClassDB::bind_method(D_METHOD("get_rotation_order"), &AxisMocapReceiver::get_rotation_order);
    ClassDB::bind_method(D_METHOD("set_skeleton_kind", "kind"), &AxisMocapReceiver::set_skeleton_kind);
    ClassDB::bind_method(D_METHOD("get_skeleton_kind"), &AxisMocapReceiver::get_skeleton_kind);
    ClassDB::bind_method(D_METHOD("set_simulate", "enabled"), &AxisMocapReceiver::set_simulate);
    ClassDB::bind_method(D_METHOD("get_simulate"), &AxisMocapReceiver::get_simulate);
    ClassDB::bind_method(D_METHOD("set_simulator_avatars", "count"),
                         &AxisMocapReceiver::set_simulator_avatars);
    ClassDB::bind_method(D_METHOD("get_simulator_avatars"), &AxisMocapReceiver::get_simulator_avatars);
    ClassDB::bind_method(D_METHOD("set_simulator_rate", "rate"), &AxisMocapReceiver::set_simulator_rate);
    ClassDB::bind_method(D_METHOD("get_simulator_rate"), &AxisMocapReceiver::get_simulator_rate);
    ClassDB::bind_method(D_METHOD("set_simulator_packets", "packets"),
                         &AxisMocapReceiver::set_simulator_packets);
    ClassDB::bind_method(D_METHOD("get_simulator_packets"), &AxisMocapReceiver::get_simulator_packets);
    ClassDB::bind_method(D_METHOD("set_emit_calc_frames", "enabled"),
                         &AxisMocapReceiver::set_emit_calc_frames);
    ClassDB::bind_method(D_METHOD("get_emit_calc_frames"), &AxisMocapReceiver::get_emit_calc_frames);

    ClassDB::bind_method(D_METHOD("set_publish_xr_trackers", "enabled"),
                         &AxisMocapReceiver::set_publish_xr_trackers);
    ClassDB::bind_method(D_METHOD("get_publish_xr_trackers"), &AxisMocapReceiver::get_publish_xr_trackers);
    ClassDB::bind_method(D_METHOD("set_xr_tracker_prefix", "prefix"),
                         &AxisMocapReceiver::set_xr_tracker_prefix);
    ClassDB::bind_method(D_METHOD("get_xr_tracker_prefix"), &AxisMocapReceiver::get_xr_tracker_prefix);
    ClassDB::bind_method(D_METHOD("get_xr_tracker_name", "avatar", "tracker"),
                         &AxisMocapReceiver::get_xr_tracker_name, DEFVAL(XR_TRACKER_BODY));

    ClassDB::bind_method(D_METHOD("start"), &AxisMocapReceiver::start);
    ClassDB::bind_method(D_METHOD("stop"), &AxisMocapReceiver::stop);
    ClassDB::bind_method(D_METHOD("is_running"), &AxisMocapReceiver::is_running);
    ClassDB::bind_method(D_METHOD("is_source_connected"), &AxisMocapReceiver::is_source_connected);
    ClassDB::bind_method(D_METHOD("get_avatars"), &AxisMocapReceiver::get_avatars);
    ClassDB::bind_method(D_METHOD("get_bone_transform", "avatar", "bone"),
                         &AxisMocapReceiver::get_bone_transform);
    ClassDB::bind_method(D_METHOD("get_bone_global_transform", "avatar", "bone"),
                         &AxisMocapReceiver::get_bone_global_transform);
    ClassDB::bind_method(D_METHOD("get_calc_frame", "avatar"), &AxisMocapReceiver::get_calc_frame);
    ClassDB::bind_method(D_METHOD("get_timecode", "avatar"), &AxisMocapReceiver::get_timecode);
    ClassDB::bind_method(D_METHOD("get_stats"), &AxisMocapReceiver::get_stats);
    ClassDB::bind_static_method("AxisMocapReceiver", D_METHOD("get_bone_names", "skeleton_kind"),
                                &AxisMocapReceiver::get_bone_names);
    ClassDB::bind_static_method("AxisMocapReceiver", D_METHOD("get_bone_parents", "skeleton_kind"),
                                &AxisMocapReceiver::get_bone_parents);
    ClassDB::bind_static_method("AxisMocapReceiver", D_METHOD("get_bone_rest_offsets", "skeleton_kind"),
                                &AxisMocapReceiver::get_bone_rest_offsets);

    ADD_PROPERTY(PropertyInfo(Variant::STRING, "host"), "set_host", "get_host");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "port", PROPERTY_HINT_RANGE, "0,65535"), "set_port", "get_port");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "transport", PROPERTY_HINT_ENUM, "TCP,UDP"), "set_transport",
                 "get_transport");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "autostart"), "set_autostart", "get_autostart");
    ADD_PROPERTY(
        PropertyInfo(Variant::FLOAT, "reconnect_interval", PROPERTY_HINT_RANGE, "0.02,10,0.01,suffix:s"),
        "set_reconnect_interval", "get_reconnect_interval");
    ADD_PROPERTY(PropertyInfo(Variant::FLOAT, "stale_timeout", PROPERTY_HINT_RANGE, "0.05,30,0.01,suffix:s"),
                 "set_stale_timeout", "get_stale_timeout");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "rotation_order", PROPERTY_HINT_ENUM, "XYZ,XZY,YXZ,YZX,ZXY,ZYX"),
                 "set_rotation_order", "get_rotation_order");
    ADD_PROPERTY(
        PropertyInfo(Variant::INT, "skeleton_kind", PROPERTY_HINT_ENUM, "Axis Studio,Axis Neuron (legacy)"),
        "set_skeleton_kind", "get_skeleton_kind");
    ADD_GROUP("Simulator", "");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "simulate"), "set_simulate", "get_simulate");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "simulator_avatars", PROPERTY_HINT_RANGE, "1,32"),
                 "set_simulator_avatars", "get_simulator_avatars");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "simulator_rate", PROPERTY_HINT_RANGE, "1,240,1,suffix:Hz"),
                 "set_simulator_rate", "get_simulator_rate");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "simulator_packets", PROPERTY_HINT_ENUM,
                              "Binary BVH,BVH string,Calc,Binary BVH + Calc"),
                 "set_simulator_packets", "get_simulator_packets");
    ADD_GROUP("", "");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "emit_calc_frames"), "set_emit_calc_frames",
                 "get_emit_calc_frames");

    ADD_GROUP("XR Trackers", "");
    ADD_PROPERTY(PropertyInfo(Variant::BOOL, "publish_xr_trackers"), "set_publish_xr_trackers",
                 "get_publish_xr_trackers");
    ADD_PROPERTY(PropertyInfo(Variant::STRING, "xr_tracker_prefix"), "set_xr_tracker_prefix",
                 "get_xr_tracker_prefix");
    ADD_GROUP("", "");

    bind_remote_methods();
    ADD_SIGNAL(MethodInfo("connected"));
    ADD_SIGNAL(MethodInfo("disconnected", PropertyInfo(Variant::STRING, "reason")));
    ADD_SIGNAL(MethodInfo("avatar_added", PropertyInfo(Variant::INT, "index"),
                          PropertyInfo(Variant::STRING, "name")));
    ADD_SIGNAL(MethodInfo("avatar_lost", PropertyInfo(Variant::INT, "index"),
                          PropertyInfo(Variant::STRING, "name")));
    ADD_SIGNAL(MethodInfo("calc_frame_received", PropertyInfo(Variant::INT, "index")));
    ADD_SIGNAL(MethodInfo("error_occurred", PropertyInfo(Variant::STRING, "message")));

    BIND_ENUM_CONSTANT(TRANSPORT_TCP);
    BIND_ENUM_CONSTANT(TRANSPORT_UDP);
    BIND_ENUM_CONSTANT(ROTATION_ORDER_XYZ);
    BIND_ENUM_CONSTANT(ROTATION_ORDER_XZY);
    BIND_ENUM_CONSTANT(ROTATION_ORDER_YXZ);
    BIND_ENUM_CONSTANT(ROTATION_ORDER_YZX);
    BIND_ENUM_CONSTANT(ROTATION_ORDER_ZXY);
    BIND_ENUM_CONSTANT(ROTATION_ORDER_ZYX);
    BIND_ENUM_CONSTANT(SKELETON_AXIS_STUDIO);
    BIND_ENUM_CONSTANT(SKELETON_AXIS_NEURON);
    BIND_ENUM_CONSTANT(SIMULATOR_PACKETS_BVH);
    BIND_ENUM_CONSTANT(SIMULATOR_PACKETS_BVH_STRING);
    BIND_ENUM_CONSTANT(SIMULATOR_PACKETS_CALC);
    BIND_ENUM_CONSTANT(XR_TRACKER_BODY);
    BIND_ENUM_CONSTANT(XR_TRACKER_LEFT_HAND);
    BIND_ENUM_CONSTANT(XR_TRACKER_RIGHT_HAND);
    BIND_ENUM_CONSTANT(SIMULATOR_PACKETS_BVH_AND_CALC);
}
