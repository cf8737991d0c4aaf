// AxisMocapReceiver: a Node that owns a core Receiver (socket + network thread, or the in-process
// simulator) and turns its events into signals on the main thread.
#pragma once

#include "configuration_warnings.h"
#include "core/net/receiver.h"
#include "core/retarget/source_pose.h"
#include "core/retarget/source_skeleton.h"

#include <godot_cpp/classes/node.hpp>
#include <godot_cpp/variant/dictionary.hpp>
#include <godot_cpp/variant/packed_int32_array.hpp>
#include <godot_cpp/variant/packed_string_array.hpp>
#include <godot_cpp/variant/packed_vector3_array.hpp>
#include <godot_cpp/variant/transform3d.hpp>
#include <godot_cpp/variant/typed_array.hpp>
#include <memory>
#include <vector>

namespace godot {

class AxisMocapReceiver : public Node {
    GDCLASS(AxisMocapReceiver, Node)

  public:
    enum Transport { TRANSPORT_TCP, TRANSPORT_UDP };
    enum RotationOrder {
        ROTATION_ORDER_XYZ,
        ROTATION_ORDER_XZY,
        ROTATION_ORDER_YXZ,
        ROTATION_ORDER_YZX,
        ROTATION_ORDER_ZXY,
        ROTATION_ORDER_ZYX,
    };
    enum SkeletonKind { SKELETON_AXIS_STUDIO, SKELETON_AXIS_NEURON };
    enum SimulatorPackets {
        SIMULATOR_PACKETS_BVH,
        SIMULATOR_PACKETS_BVH_STRING,
        SIMULATOR_PACKETS_CALC,
        SIMULATOR_PACKETS_BVH_AND_CALC, // both kinds on one connection, as with both broadcasts on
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
    void set_emit_calc_frames(bool p_emit) { emit_calc_frames = p_emit; }
    bool get_emit_calc_frames() const { return emit_calc_frames; }

    bool start();
    void stop();
    bool is_running() const;
    bool is_source_connected() const;

    TypedArray<Dictionary> get_avatars() const;
    Transform3D get_bone_transform(int p_avatar, int p_bone) const;
    Transform3D get_bone_global_transform(int p_avatar, int p_bone) const;
    Dictionary get_calc_frame(int p_avatar) const;
    Dictionary get_timecode(int p_avatar) const;
    Dictionary get_stats() const;
    static PackedStringArray get_bone_names(SkeletonKind p_kind);
    static PackedInt32Array get_bone_parents(SkeletonKind p_kind);
    static PackedVector3Array get_bone_rest_offsets(SkeletonKind p_kind);

    // For the other classes of the extension (not bound).
    const axis::Receiver& core() const { return *receiver; }
    const axis::SourceSkeleton& source_skeleton() const { return source; }
    // Avatar index for a name ("" = p_index), or -1 when no avatar has that name.
    int64_t resolve_avatar(int p_index, const String& p_name) const;
    // Bumps whenever the source skeleton (kind or rotation order) changes.
    uint64_t get_source_revision() const { return source_revision; }
    // Source pose of the newest BVH frame of an avatar; false when none has arrived.
    bool latest_pose(int64_t p_avatar, axis::SourcePose& r_pose, axis::FrameInfo* r_info = nullptr,
                     uint32_t* r_frame_index = nullptr) const;

    AXIS_CONFIGURATION_WARNINGS(receiver_warnings)

  protected:
    static void _bind_methods();
    void _notification(int p_what);

  private:
    void drain_events();
    void poll_calc_frames();
    void restart_if_running();
    void refresh_source_skeleton();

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
    bool emit_calc_frames = false;

    std::unique_ptr<axis::Receiver> receiver;
    axis::SourceSkeleton source;
    uint64_t source_revision = 1;
    bool was_connected = false;

    // Scratch, reused so that the per-frame paths do not allocate.
    mutable axis::BvhFrame scratch_bvh;
    mutable axis::SourcePose scratch_pose;
    mutable std::vector<axis::AvatarInfo> scratch_avatars;
    std::vector<uint64_t> calc_sequence; // last calc sequence announced, per avatar index
    mutable axis::CalcFrame scratch_calc;
};

} // namespace godot

VARIANT_ENUM_CAST(AxisMocapReceiver::Transport);
VARIANT_ENUM_CAST(AxisMocapReceiver::RotationOrder);
VARIANT_ENUM_CAST(AxisMocapReceiver::SkeletonKind);
VARIANT_ENUM_CAST(AxisMocapReceiver::SimulatorPackets);
