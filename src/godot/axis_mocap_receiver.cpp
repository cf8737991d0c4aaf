#include "axis_mocap_receiver.h"

#include "assign_changed.h"
#include "bind_macros.h"
#include "core/base/clock.h"
#include "core/protocol/bone_table.h"
#include "core/sim/simulated_source.h"
#include "godot_conversions.h"

#include <algorithm>
#include <cmath>
#include <godot_cpp/classes/engine.hpp>
#include <godot_cpp/classes/project_settings.hpp>
#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/variant/packed_int32_array.hpp>
#include <godot_cpp/variant/packed_vector3_array.hpp>
#include <godot_cpp/variant/packed_vector4_array.hpp>
#include <godot_cpp/variant/utility_functions.hpp>
#include <string>

using namespace godot;
using axis_godot::range_hint;
using axis_godot::to_godot;

AxisMocapReceiver::AxisMocapReceiver() : receiver(std::make_unique<axis::Receiver>()) {
    refresh_source_skeleton();
}

AxisMocapReceiver::~AxisMocapReceiver() {
    stop();
}

void AxisMocapReceiver::refresh_source_skeleton() {
    skeleton = axis::SourceSkeleton::standard(axis_godot::to_core(skeleton_kind),
                                              axis_godot::to_core(rotation_order));
    ++skeleton_changes;
}

void AxisMocapReceiver::restart_if_running() {
    if (is_running()) {
        stop();
        start();
    }
}

void AxisMocapReceiver::connection_setting_changed() {
    restart_if_running();
    update_configuration_warnings();
}

void AxisMocapReceiver::set_host(const String& p_host) {
    if (axis_godot::assign_changed(host, p_host)) {
        connection_setting_changed();
    }
}

void AxisMocapReceiver::set_port(int p_port) {
    if (axis_godot::assign_changed(port, std::clamp(p_port, 0, 65535))) {
        connection_setting_changed();
    }
}

void AxisMocapReceiver::set_transport(Transport p_transport) {
    if (axis_godot::assign_changed(transport, p_transport)) {
        connection_setting_changed();
    }
}

void AxisMocapReceiver::set_reconnect_interval(double p_seconds) {
    // Read by the next start().
    reconnect_interval =
        std::clamp(p_seconds, axis::kMinReconnectMs / 1000.0, axis::kMaxReconnectMs / 1000.0);
}

void AxisMocapReceiver::set_stale_timeout(double p_seconds) {
    stale_timeout =
        std::clamp(p_seconds, axis::kMinStaleTimeoutMs / 1000.0, axis::kMaxStaleTimeoutMs / 1000.0);
}

void AxisMocapReceiver::set_rotation_order(RotationOrder p_order) {
    if (axis_godot::assign_changed(rotation_order, p_order)) {
        refresh_source_skeleton();
        restart_if_running(); // a session poses with one skeleton; the simulator encodes in this order too
    }
}

void AxisMocapReceiver::set_skeleton_kind(SkeletonKind p_kind) {
    if (axis_godot::assign_changed(skeleton_kind, p_kind)) {
        refresh_source_skeleton();
        restart_if_running(); // a session poses every frame with one skeleton
    }
}

void AxisMocapReceiver::set_publish_xr_trackers(bool p_publish) {
    if (axis_godot::assign_changed(publish_xr_trackers, p_publish)) {
        republish_xr_trackers();
    }
}

void AxisMocapReceiver::set_xr_tracker_prefix(const String& p_prefix) {
    if (axis_godot::assign_changed(xr_tracker_prefix, p_prefix)) {
        republish_xr_trackers();
    }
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

void AxisMocapReceiver::hand_xr_frames() {
    if (!xr_publisher.set_skeleton(skeleton, skeleton_changes)) {
        return;
    }
    const int64_t now = axis::monotonic_ns();
    for (size_t slot = 0; slot < xr_publisher.slot_count(); ++slot) {
        const int64_t avatar = xr_publisher.slot_avatar(slot);
        if (avatar >= 0) {
            // Half the stale timeout: the trackers say "no data" before the avatar is dropped.
            xr_publisher.update(slot, feed.latest(avatar), now, stale_timeout * 0.5);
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
    if (axis_godot::assign_changed(simulate, p_simulate)) {
        connection_setting_changed();
    }
}

void AxisMocapReceiver::simulator_setting_changed(bool p_changed) {
    if (p_changed && simulate) {
        restart_if_running();
    }
}

void AxisMocapReceiver::set_simulator_avatars(int p_count) {
    simulator_setting_changed(
        axis_godot::assign_changed(simulator_avatars, std::clamp(p_count, 1, axis::kMaxSimAvatars)));
}

void AxisMocapReceiver::set_simulator_rate(int p_rate) {
    simulator_setting_changed(axis_godot::assign_changed(
        simulator_rate, std::clamp(p_rate, axis::kMinSimRateHz, axis::kMaxSimRateHz)));
}

void AxisMocapReceiver::set_simulator_packets(SimulatorPackets p_packets) {
    simulator_setting_changed(axis_godot::assign_changed(simulator_packets, p_packets));
}

void AxisMocapReceiver::set_simulator_file(const String& p_path) {
    simulator_setting_changed(axis_godot::assign_changed(simulator_file, p_path));
    update_configuration_warnings();
}

void AxisMocapReceiver::set_simulator_loop(bool p_loop) {
    simulator_setting_changed(axis_godot::assign_changed(simulator_loop, p_loop));
}

axis::ReceiverConfig AxisMocapReceiver::session_config(std::shared_ptr<axis::PoseHub>& r_hub) {
    axis::ReceiverConfig config;
    config.transport = simulate                       ? axis::Transport::Simulated
                       : transport == TRANSPORT_UDP   ? axis::Transport::Udp
                       : uses_multiplayer_transport() ? axis::Transport::Relay
                                                      : axis::Transport::Tcp;
    config.host = axis_godot::to_std(host);
    config.port = uint16_t(port);
    config.reconnect_max_ms = int(std::lround(reconnect_interval * 1000.0)); // the core clamps the rest
    config.stale_timeout_ms = int(std::lround(stale_timeout * 1000.0));
    axis::SimulatorConfig sim;
    sim.avatar_count = simulator_avatars;
    sim.rate_hz = simulator_rate;
    sim.rotation_order = axis_godot::to_core(rotation_order);
    // Recorders read every frame from here (through the feed's taps); drained every process.
    config.enable_record_queue = true;
    sim.kind = simulator_packets == SIMULATOR_PACKETS_CALC         ? axis::SimPacketKind::Calc
               : simulator_packets == SIMULATOR_PACKETS_BVH_STRING ? axis::SimPacketKind::String
                                                                   : axis::SimPacketKind::BvhB;
    apply_remote_config(config, sim);
    apply_relay_config(config);
    sim.with_calc = simulator_packets == SIMULATOR_PACKETS_BVH_AND_CALC;
    if (!simulator_file.is_empty()) {
        // A .bvh file's motion is encoded with the settings above; a capture sends its own bytes.
        sim.source = simulator_file.get_extension().to_lower() == "bvh" ? axis::SimSource::BvhFile
                                                                        : axis::SimSource::Capture;
        sim.path = axis_godot::to_std(ProjectSettings::get_singleton()->globalize_path(simulator_file));
        sim.loop = simulator_loop;
    }
    if (simulate) {
        config.source = axis::simulated_source(sim);
    }
    // The session's skeleton: every frame is posed with it on the receive thread, and the rigs
    // retargeted there (they live as long as this node) run on that pose.
    r_hub = std::make_shared<axis::PoseHub>(skeleton, rigs);
    config.observer = r_hub;
    return config;
}

bool AxisMocapReceiver::start() {
    if (receiver->running()) {
        return true;
    }
    std::shared_ptr<axis::PoseHub> session_hub;
    const axis::ReceiverConfig config = session_config(session_hub);
    // A fresh core receiver per start: avatars, mailboxes and stats describe this session only.
    receiver = std::make_unique<axis::Receiver>();
    hub = std::move(session_hub);
    feed.set_hub(hub); // sequences restart with the new session
    calc_taps.clear();
    calc_sequence.clear();
    was_connected = false;
    std::string error;
    if (!receiver->start(config, &error)) {
        const String message = "AxisMocapReceiver: " + to_godot(error);
        UtilityFunctions::push_warning(message);
        emit_signal(AXIS_NAME(error_occurred), message);
        return false;
    }
    connect_relay_signals(true);
    set_process(true);
    return true;
}

void AxisMocapReceiver::stop() {
    if (!receiver->running()) {
        return;
    }
    receiver->stop();
    connect_relay_signals(false);
    // Events queued before the join (the final Disconnected, lost avatars) still reach the signals.
    if (is_inside_tree()) {
        drain_events();
    }
    if (was_connected) {
        was_connected = false;
        emit_signal(AXIS_NAME(disconnected), String("stopped"));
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
        if (is_running()) {
            connect_relay_signals(true); // started before it was in a tree: the relay needs the tree's
        }
        set_process(true);
        break;
    case NOTIFICATION_PROCESS:
        drain_events();
        // Keeps the record queue short whether or not anybody records; fills the BVH and Calc taps.
        drain_record_queue();
        publish_relay();
        report_calc_tap_overflows();
        if (publish_xr_trackers) {
            hand_xr_frames();
        }
        hand_prop_poses();
        if (emit_calc_frames) {
            poll_calc_frames();
        }
        break;
    case NOTIFICATION_EXIT_TREE:
        stop();
        detach_props();
        break;
    case NOTIFICATION_PREDELETE:
        receiver->stop();
        xr_publisher.remove_all();
        detach_props();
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
            emit_signal(AXIS_NAME(connected));
            break;
        case axis::ReceiverEventType::Disconnected:
            was_connected = false;
            emit_signal(AXIS_NAME(disconnected), to_godot(event.message_view()));
            break;
        case axis::ReceiverEventType::AvatarAdded:
            if (publish_xr_trackers) {
                xr_publisher.add_avatar(event.avatar_index, to_godot(event.avatar_name.view()));
            }
            emit_signal(AXIS_NAME(avatar_added), int64_t(event.avatar_index),
                        to_godot(event.avatar_name.view()));
            break;
        case axis::ReceiverEventType::AvatarLost:
            xr_publisher.remove_avatar(event.avatar_index);
            emit_signal(AXIS_NAME(avatar_lost), int64_t(event.avatar_index),
                        to_godot(event.avatar_name.view()));
            break;
        case axis::ReceiverEventType::Error:
            emit_signal(AXIS_NAME(error_occurred), to_godot(event.message_view()));
            break;
        }
    }
}

String AxisMocapReceiver::avatar_index_hint() {
    return range_hint(0, axis::kMaxAvatars - 1, "1,or_greater");
}

int64_t AxisMocapReceiver::resolve_avatar(int p_index, const String& p_name) const {
    if (p_name.is_empty()) {
        return p_index;
    }
    return receiver->find_avatar(axis_godot::to_std(p_name));
}

const axis::PerformerFrame* AxisMocapReceiver::shared_frame(int64_t p_avatar) const {
    return feed.latest(p_avatar);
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
    drain_record_queue(); // frames queued before the tap opened belong to nobody
    return feed.open_tap(uint32_t(p_avatar));
}

void AxisMocapReceiver::close_stream_tap(int p_tap) {
    feed.close_tap(p_tap);
}

const axis::PerformerFrame* AxisMocapReceiver::next_stream_frame(int p_tap) {
    drain_record_queue();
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
        const axis::StreamStats& motion = avatar.stats.motion;
        const axis::StreamStats& calc = avatar.stats.calc;
        entry["frames"] = int64_t(avatar.stats.frames);
        entry["latency_ms"] =
            avatar.stats.last_receive_ns > 0 ? double(now - avatar.stats.last_receive_ns) / 1e6 : -1.0;
        // Unprefixed: the motion (BVH) stream, what drives the rigs; calc_*: the Calc stream.
        entry["fps"] = motion.fps;
        entry["frames_missing"] = int64_t(motion.frames_missing);
        entry["jitter_ms"] = motion.jitter_ms;
        entry["last_frame_index"] = int64_t(motion.last_frame_index);
        entry["calc_fps"] = calc.fps;
        entry["calc_frames_missing"] = int64_t(calc.frames_missing);
        entry["calc_jitter_ms"] = calc.jitter_ms;
        entry["calc_last_frame_index"] = int64_t(calc.last_frame_index);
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
    // Live poses, each made once on the receive thread; the recorders' taps pose theirs here.
    result["pose_decodes"] = int64_t(hub ? hub->poses() : 0);
    result["main_thread_pose_decodes"] = int64_t(feed.decode_count());
    result["receive_thread_retargets"] = int64_t(rigs->runs());
    // The Calc taps' handles close them when freed: these show that a freed handle costs nothing.
    result["calc_taps"] = int64_t(calc_taps.open_count());
    result["calc_tap_frames"] = int64_t(calc_taps.queued());
    relay_stats(result);
    return result;
}

PackedStringArray AxisMocapReceiver::get_bone_names(SkeletonKind p_kind) {
    PackedStringArray names;
    for (std::string_view name : axis::bone_table(axis_godot::to_core(p_kind)).names) {
        names.push_back(to_godot(name));
    }
    return names;
}

PackedInt32Array AxisMocapReceiver::get_bone_parents(SkeletonKind p_kind) {
    PackedInt32Array parents;
    for (int parent : axis::bone_table(axis_godot::to_core(p_kind)).parents) {
        parents.push_back(parent);
    }
    return parents;
}

PackedVector3Array AxisMocapReceiver::get_bone_rest_offsets(SkeletonKind p_kind) {
    PackedVector3Array offsets;
    for (const glm::vec3& offset : axis::SourceSkeleton::standard(axis_godot::to_core(p_kind)).rest_offsets) {
        offsets.push_back(to_godot(offset));
    }
    return offsets;
}

void AxisMocapReceiver::_bind_methods() {
    // The Scene dock calls the virtual; this makes the same list readable from scripts and tests.
    AXIS_BIND_METHOD(get_configuration_warnings);
    AXIS_BIND_METHODS(start, stop, is_running, is_source_connected, get_avatars, get_stats);
    AXIS_BIND_METHOD_DEFVAL(get_xr_tracker_name, ("avatar", "tracker"), DEFVAL(XR_TRACKER_BODY));
    AXIS_BIND_METHOD(get_bone_transform, "avatar", "bone");
    AXIS_BIND_METHOD(get_bone_global_transform, "avatar", "bone");
    AXIS_BIND_METHOD(get_timecode, "avatar");
    AXIS_BIND_STATIC_METHOD(get_bone_names, "skeleton_kind");
    AXIS_BIND_STATIC_METHOD(get_bone_parents, "skeleton_kind");
    AXIS_BIND_STATIC_METHOD(get_bone_rest_offsets, "skeleton_kind");

    AXIS_BIND_PROPERTY(STRING, host, "host");
    AXIS_BIND_PROPERTY_RANGE(INT, port, "port", "0,65535");
    AXIS_BIND_PROPERTY_ENUM(transport, "transport", "TCP,UDP,Multiplayer");
    AXIS_BIND_PROPERTY(BOOL, autostart, "enabled");
    AXIS_BIND_PROPERTY_RANGE(
        FLOAT, reconnect_interval, "seconds",
        range_hint(axis::kMinReconnectMs / 1000.0, axis::kMaxReconnectMs / 1000.0, "0.01,suffix:s"));
    AXIS_BIND_PROPERTY_RANGE(
        FLOAT, stale_timeout, "seconds",
        range_hint(axis::kMinStaleTimeoutMs / 1000.0, axis::kMaxStaleTimeoutMs / 1000.0, "0.01,suffix:s"));
    AXIS_BIND_PROPERTY_ENUM(rotation_order, "order", "XYZ,XZY,YXZ,YZX,ZXY,ZYX");
    AXIS_BIND_PROPERTY_ENUM(skeleton_kind, "kind", "Axis Studio,Axis Neuron (legacy)");
    ADD_GROUP("Simulator", "");
    AXIS_BIND_PROPERTY(BOOL, simulate, "enabled");
    AXIS_BIND_PROPERTY_RANGE(INT, simulator_avatars, "count", range_hint(1, axis::kMaxSimAvatars));
    AXIS_BIND_PROPERTY_RANGE(INT, simulator_rate, "rate",
                             range_hint(axis::kMinSimRateHz, axis::kMaxSimRateHz, "1,suffix:Hz"));
    AXIS_BIND_PROPERTY_ENUM(simulator_packets, "packets", "Binary BVH,BVH string,Calc,Binary BVH + Calc");
    AXIS_BIND_PROPERTY(STRING, simulator_file, "path", PROPERTY_HINT_FILE, "*.bvh,*.axcap");
    AXIS_BIND_PROPERTY(BOOL, simulator_loop, "enabled");
    ADD_GROUP("", "");
    AXIS_BIND_PROPERTY(BOOL, emit_calc_frames, "enabled");
    ADD_GROUP("XR Trackers", "");
    AXIS_BIND_PROPERTY(BOOL, publish_xr_trackers, "enabled");
    AXIS_BIND_PROPERTY(STRING, xr_tracker_prefix, "prefix");
    ADD_GROUP("", "");

    bind_remote_methods();
    bind_calc_methods();
    bind_relay_methods();
    AXIS_ADD_SIGNAL(connected);
    AXIS_ADD_SIGNAL(disconnected, AXIS_ARG(STRING, "reason"));
    AXIS_ADD_SIGNAL(avatar_added, AXIS_ARG(INT, "index"), AXIS_ARG(STRING, "name"));
    AXIS_ADD_SIGNAL(avatar_lost, AXIS_ARG(INT, "index"), AXIS_ARG(STRING, "name"));
    AXIS_ADD_SIGNAL(calc_frame_received, AXIS_ARG(INT, "index"));
    AXIS_ADD_SIGNAL(error_occurred, AXIS_ARG(STRING, "message"));

    AXIS_BIND_ENUM_CONSTANTS(TRANSPORT_TCP, TRANSPORT_UDP, TRANSPORT_MULTIPLAYER);
    AXIS_BIND_ENUM_CONSTANTS(ROTATION_ORDER_XYZ, ROTATION_ORDER_XZY, ROTATION_ORDER_YXZ, ROTATION_ORDER_YZX,
                             ROTATION_ORDER_ZXY, ROTATION_ORDER_ZYX);
    AXIS_BIND_ENUM_CONSTANTS(SKELETON_AXIS_STUDIO, SKELETON_AXIS_NEURON);
    AXIS_BIND_ENUM_CONSTANTS(SIMULATOR_PACKETS_BVH, SIMULATOR_PACKETS_BVH_STRING, SIMULATOR_PACKETS_CALC,
                             SIMULATOR_PACKETS_BVH_AND_CALC);
    AXIS_BIND_ENUM_CONSTANTS(XR_TRACKER_BODY, XR_TRACKER_LEFT_HAND, XR_TRACKER_RIGHT_HAND);
}
