// AxisMocapReceiver: a Node that owns a core Receiver (socket + network thread, or the in-process
// simulator) and turns its events into signals on the main thread.
#pragma once

#include "axis_mocap_calc_tap.h"
#include "axis_mocap_xr_publisher.h"
#include "configuration_warnings.h"
#include "core/live/calc_taps.h"
#include "core/live/performer_feed.h"
#include "core/live/pose_hub.h"
#include "core/live/rig_source.h"
#include "core/live/rig_table.h"
#include "core/net/receiver.h"
#include "core/relay/relay_outbox.h"
#include "core/retarget/source_pose.h"
#include "core/retarget/source_skeleton.h"
#include "core/sim/simulator_config.h"
#include "mocap_enums.h"

#include <algorithm>
#include <godot_cpp/classes/node.hpp>
#include <godot_cpp/variant/dictionary.hpp>
#include <godot_cpp/variant/packed_byte_array.hpp>
#include <godot_cpp/variant/packed_int32_array.hpp>
#include <godot_cpp/variant/packed_string_array.hpp>
#include <godot_cpp/variant/packed_vector3_array.hpp>
#include <godot_cpp/variant/transform3d.hpp>
#include <godot_cpp/variant/typed_array.hpp>
#include <memory>
#include <vector>

namespace godot {

class AxisMocapProp3D;

// Also the RigSource of the modifiers that follow it (their RigDriver, core/live/rig_driver.h).
// RotationOrder and SkeletonKind come from mocap_enums.h (bound here, as AxisMocapReceiver's).
class AxisMocapReceiver : public Node, public axis::RigSource, public mocap_enums::AxisMocapReceiver {
    GDCLASS(AxisMocapReceiver, Node)

  public:
    // MULTIPLAYER: a stage's relay packets through the tree's SceneMultiplayer (a viewer).
    enum Transport { TRANSPORT_TCP, TRANSPORT_UDP, TRANSPORT_MULTIPLAYER };
    enum SimulatorPackets {
        SIMULATOR_PACKETS_BVH,
        SIMULATOR_PACKETS_BVH_STRING,
        SIMULATOR_PACKETS_CALC,
        SIMULATOR_PACKETS_BVH_AND_CALC, // both kinds on one connection, as with both broadcasts on
    };
    enum XrTracker {
        XR_TRACKER_BODY = AxisMocapXrPublisher::TRACKER_BODY,
        XR_TRACKER_LEFT_HAND = AxisMocapXrPublisher::TRACKER_LEFT_HAND,
        XR_TRACKER_RIGHT_HAND = AxisMocapXrPublisher::TRACKER_RIGHT_HAND,
    };

    AxisMocapReceiver();
    ~AxisMocapReceiver() override;

    void set_host(const String& p_host);
    String get_host() const { return host; }
    void set_port(int p_port);
    int get_port() const { return port; }
    void set_transport(Transport p_transport);
    Transport get_transport() const { return transport; }
    void set_autostart(bool p_autostart) { autostart = p_autostart; }
    bool get_autostart() const { return autostart; }
    void set_reconnect_interval(double p_seconds);
    double get_reconnect_interval() const { return reconnect_interval; }
    void set_stale_timeout(double p_seconds);
    double get_stale_timeout() const { return stale_timeout; }
    void set_rotation_order(RotationOrder p_order);
    RotationOrder get_rotation_order() const { return rotation_order; }
    void set_skeleton_kind(SkeletonKind p_kind);
    SkeletonKind get_skeleton_kind() const { return skeleton_kind; }
    void set_simulate(bool p_simulate);
    bool get_simulate() const { return simulate; }
    void set_simulator_avatars(int p_count);
    int get_simulator_avatars() const { return simulator_avatars; }
    void set_simulator_rate(int p_rate);
    int get_simulator_rate() const { return simulator_rate; }
    void set_simulator_packets(SimulatorPackets p_packets);
    SimulatorPackets get_simulator_packets() const { return simulator_packets; }
    // A .bvh motion file or a capture (.axcap) the simulator plays instead of its built-in walk
    // (res://, user:// or a system path; empty: the walk). A capture plays as the CLI's `replay`
    // does (core/sim/capture_source.h): its own timing, packets and senders, cut at whole frames.
    void set_simulator_file(const String& p_path);
    String get_simulator_file() const { return simulator_file; }
    // Start a file over at its end (default); false: the simulator ends there, like a server
    // closing (disconnected follows).
    void set_simulator_loop(bool p_loop);
    bool get_simulator_loop() const { return simulator_loop; }
    void set_emit_calc_frames(bool p_emit) { emit_calc_frames = p_emit; }
    bool get_emit_calc_frames() const { return emit_calc_frames; }
    void set_publish_xr_trackers(bool p_publish);
    bool get_publish_xr_trackers() const { return publish_xr_trackers; }
    void set_xr_tracker_prefix(const String& p_prefix);
    String get_xr_tracker_prefix() const { return xr_tracker_prefix; }
    String get_xr_tracker_name(int p_avatar, XrTracker p_tracker) const;

    // Multiplayer relay (axis_mocap_receiver_relay.cpp): a stage publishes every performer to the
    // tree's multiplayer peers; a viewer uses TRANSPORT_MULTIPLAYER.
    void set_relay_to_multiplayer(bool p_relay);
    bool get_relay_to_multiplayer() const { return relay_to_multiplayer; }
    void set_relay_channel(int p_channel);
    int get_relay_channel() const { return relay_channel; }

    bool start();
    void stop();
    bool is_running() const;
    bool is_source_connected() const;

    TypedArray<Dictionary> get_avatars() const;
    Transform3D get_bone_transform(int p_avatar, int p_bone) const;
    Transform3D get_bone_global_transform(int p_avatar, int p_bone) const;
    // Calc (raw sensor) data (axis_mocap_receiver_calc.cpp): the newest frame, and the lossless
    // taps that keep every frame of an avatar until their handle (AxisMocapCalcTap) takes them.
    Dictionary get_calc_frame(int p_avatar) const;
    Ref<AxisMocapCalcTap> open_calc_tap(int p_avatar, int p_capacity);
    Dictionary get_timecode(int p_avatar) const;
    Dictionary get_stats() const;
    static PackedStringArray get_bone_names(SkeletonKind p_kind);
    static PackedInt32Array get_bone_parents(SkeletonKind p_kind);
    static PackedVector3Array get_bone_rest_offsets(SkeletonKind p_kind);

    // Remote control of Axis Studio (axis_mocap_receiver_remote.cpp). Each returns the request id
    // that command_replied reports; p_avatar is an avatar index (int), a name, or "" for all.
    void set_command_host(const String& p_host) { command_host = p_host; }
    String get_command_host() const { return command_host; }
    void set_command_port(int p_port) { command_port = std::clamp(p_port, 0, 65535); }
    int get_command_port() const { return command_port; }
    void set_command_timeout(double p_seconds) {
        command_timeout =
            std::clamp(p_seconds, axis::kMinCommandTimeoutMs / 1000.0, axis::kMaxCommandTimeoutMs / 1000.0);
    }
    double get_command_timeout() const { return command_timeout; }
    int64_t zero_position(const Variant& p_avatar);
    int64_t calibrate(const Variant& p_avatar, bool p_manual);
    int64_t start_capture();
    int64_t stop_capture();
    int64_t start_recording(const String& p_take_name);
    int64_t stop_recording();
    int64_t resume_original_posture(const Variant& p_avatar);
    bool is_axis_recording() const { return axis_recording; }
    // Generation C props and grounding (axis_mocap_receiver_props.cpp).
    void set_simulator_prop(bool p_prop);
    bool get_simulator_prop() const { return simulator_prop; }
    TypedArray<Dictionary> get_rigid_bodies(int p_avatar) const;
    PackedInt32Array get_grounded_bones(int p_avatar) const;
    // The props that follow this receiver: each gets its own body once per process frame
    // (hand_prop_poses). Registered by the prop; kept across start()/stop(). Main thread.
    void add_prop(AxisMocapProp3D& p_prop);
    void remove_prop(AxisMocapProp3D& p_prop);

    // For the other classes of the extension (not bound).
    // The performer skeleton (kind + rotation order): the one source of truth for every consumer.
    // Part of the session's configuration: the running session poses with it.
    const axis::SourceSkeleton& source_skeleton() const { return skeleton; }
    // Avatar index for a name ("" = p_index), or -1 when no avatar has that name.
    int64_t resolve_avatar(int p_index, const String& p_name) const;
    // The inspector range of an avatar index (the modifier's, the prop's): the first kMaxAvatars
    // (as many avatars as a receiver holds), or greater, as a stream's indices need not start at 0.
    static String avatar_index_hint();
    // Bumps whenever the source skeleton (kind or rotation order) changes, for the consumers' setup
    // caches (a modifier's retargeter, the XR joint map).
    uint64_t get_source_revision() const { return skeleton_changes; }
    // The newest BVH frame of an avatar posed onto the source skeleton, shared by every consumer
    // (modifiers, XR publishers): posed (Euler -> quaternion + FK) once per stream frame on the
    // receive thread (core/live/pose_hub.h), copied here when a newer frame came. nullptr when none
    // has arrived. Valid until the next call.
    const axis::PerformerFrame* shared_frame(int64_t p_avatar) const;
    // The pose of shared_frame() and its sequence (changes with each new stream frame).
    const axis::SourcePose* shared_pose(int p_avatar_index, uint64_t* r_sequence = nullptr) const;
    // Lossless stream for recorders: every BVH frame of an avatar from now on, decoded once even
    // when several taps share the avatar. open allocates; next_stream_frame never does.
    int open_stream_tap(int64_t p_avatar);
    void close_stream_tap(int p_tap);
    // The oldest frame of the tap not yet returned (pulls the record queue first), or nullptr.
    const axis::PerformerFrame* next_stream_frame(int p_tap);
    // The Calc taps of the handles (AxisMocapCalcTap), holding every frame received until now (the
    // record queue drained first). Main thread.
    axis::CalcTaps& drained_calc_taps();

    // axis::RigSource: retargeting on the receive thread (core/live/rig_table.h) for the modifiers'
    // RigDriver. The table lives as long as this node, across start()/stop(). Main thread.
    const std::shared_ptr<axis::RigTable>& rig_table() override { return rigs; }
    const axis::PerformerFrame* latest_frame(int64_t p_avatar) override { return shared_frame(p_avatar); }

    AXIS_CONFIGURATION_WARNINGS(receiver_warnings)

  protected:
    static void _bind_methods();
    void _notification(int p_what);

  private:
    void drain_events();
    static void bind_remote_methods();
    static void bind_prop_methods();
    static void bind_calc_methods();
    static void bind_relay_methods();
    bool uses_multiplayer_transport() const { return !simulate && transport == TRANSPORT_MULTIPLAYER; }
    void apply_relay_config(axis::ReceiverConfig& r_config);
    void connect_relay_signals(bool p_connect);
    void on_relay_packet(int64_t p_sender, const PackedByteArray& p_packet);
    void on_relay_peer_connected(int64_t p_peer);
    void publish_relay();
    void relay_stats(Dictionary& r_stats) const;
    // Record queue -> the feed's BVH taps and the Calc taps, in one pass.
    void drain_record_queue();
    // error_occurred (and a warning) when a Calc tap lost frames since the last report.
    void report_calc_tap_overflows();
    void apply_remote_config(axis::ReceiverConfig& r_config, axis::SimulatorConfig& r_sim) const;
    void drain_command_events();
    int64_t send_remote(const axis::RemoteRequest& p_request);
    std::string remote_avatar_name(const Variant& p_avatar) const;
    void poll_calc_frames();
    // The session a start() runs: the core receiver's configuration and the live hub that poses
    // its frames with the source skeleton and runs the rigs (one place for both).
    axis::ReceiverConfig session_config(std::shared_ptr<axis::PoseHub>& r_hub);
    void restart_if_running();
    // After a change of a setting the connection is made with (host, port, transport, simulate).
    void connection_setting_changed();
    // After a setter of a simulator setting: a running simulator restarts to apply a change.
    void simulator_setting_changed(bool p_changed);
    void refresh_source_skeleton();
    void republish_xr_trackers();
    // Once per process frame: each XR avatar and each prop gets its part of the newest frame.
    void hand_xr_frames();
    void hand_prop_poses();
    // Leaving the tree or freed: the props look for a receiver again.
    void detach_props();

    String host = "127.0.0.1";
    int port = 7001;
    Transport transport = TRANSPORT_TCP;
    bool autostart = true;
    double reconnect_interval = 0.5;
    double stale_timeout = 1.0;
    RotationOrder rotation_order = ROTATION_ORDER_YXZ;
    SkeletonKind skeleton_kind = SKELETON_AXIS_STUDIO;
    bool simulate = false;
    int simulator_avatars = 1;
    int simulator_rate = 60;
    SimulatorPackets simulator_packets = SIMULATOR_PACKETS_BVH;
    String simulator_file;
    bool simulator_loop = true;
    bool emit_calc_frames = false;
    bool publish_xr_trackers = true;
    String xr_tracker_prefix = "/axis";
    String command_host; // UDP: Axis Studio's address for commands
    int command_port = 7003;
    double command_timeout = 3.0;
    bool axis_recording = false;
    bool simulator_prop = false;
    bool relay_to_multiplayer = false;
    int relay_channel = 0;

    axis::SourceSkeleton skeleton;
    uint64_t skeleton_changes = 0;
    std::unique_ptr<axis::Receiver> receiver;
    std::shared_ptr<axis::PoseHub> hub; // the last session's; readable after stop()
    mutable axis::PerformerFeed feed;
    axis::CalcTaps calc_taps;
    std::vector<uint64_t> calc_tap_reported; // overflows already reported, per Calc tap id
    std::shared_ptr<axis::RigTable> rigs = std::make_shared<axis::RigTable>();
    AxisMocapXrPublisher xr_publisher;
    // The registered props. The id tells whether the prop still exists (one freed outside the
    // tree never says so); the pointer saves a cast per frame.
    struct PropEntry {
        ObjectID id;
        AxisMocapProp3D* prop = nullptr;
    };
    std::vector<PropEntry> props;
    bool was_connected = false;
    std::shared_ptr<axis::relay::RelayOutbox> relay_outbox = std::make_shared<axis::relay::RelayOutbox>();
    uint64_t relay_multiplayer_id = 0; // the SceneMultiplayer whose signals are connected
    uint64_t relay_sent = 0;
    int64_t relay_send_ns = 0;    // main-thread time spent handing packets to SceneMultiplayer
    PackedByteArray relay_roster; // the newest roster, for peers that join later
    std::vector<uint8_t> relay_roster_bytes;
    axis::relay::PoseDatagram relay_datagram;
    // One array per packet count: a stage's datagrams of n packets keep their size, so resize()
    // keeps each buffer (one array for all would reallocate whenever the count changes).
    std::array<PackedByteArray, axis::relay::kMaxPosePacketsPerDatagram + 1> relay_datagram_bytes;

    // Scratch, reused so that the per-frame paths do not allocate.
    mutable axis::BvhFrame scratch_bvh;
    mutable std::vector<axis::AvatarInfo> scratch_avatars;
    std::vector<uint64_t> calc_sequence; // last calc sequence announced, per avatar index
    mutable axis::CalcFrame scratch_calc;
};

} // namespace godot

VARIANT_ENUM_CAST(AxisMocapReceiver::Transport);
VARIANT_ENUM_CAST(AxisMocapReceiver::SimulatorPackets);
VARIANT_ENUM_CAST(AxisMocapReceiver::XrTracker);
