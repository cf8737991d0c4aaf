// AxisMocapModifier3D: a SkeletonModifier3D (child of the driven Skeleton3D) that, in each
// modification pass, takes the newest frame of one avatar, retargets it through the core and
// writes the bone poses. The Skeleton3D blends the result by `influence` and skips it when inactive.
#pragma once

#include "axis_mocap_receiver.h"
#include "configuration_warnings.h"
#include "core/retarget/pose_stream.h"
#include "core/retarget/retargeter.h"
#include "mocap_skeleton.h"

#include <godot_cpp/classes/skeleton_modifier3d.hpp>
#include <godot_cpp/variant/node_path.hpp>

namespace godot {

class AxisMocapModifier3D : public SkeletonModifier3D {
    GDCLASS(AxisMocapModifier3D, SkeletonModifier3D)

  public:
    void set_receiver(const NodePath& p_path);
    NodePath get_receiver() const { return receiver_path; }
    void set_avatar_index(int p_index) { avatar_index = p_index; }
    int get_avatar_index() const { return avatar_index; }
    void set_avatar_name(const String& p_name) { avatar_name = p_name; }
    String get_avatar_name() const { return avatar_name; }
    void set_mocap_skeleton(const Ref<MocapSkeleton>& p_skeleton);
    Ref<MocapSkeleton> get_mocap_skeleton() const { return mocap_skeleton; }

    bool calibrate();
    bool has_pose() const { return pose_valid; }
    AxisMocapReceiver* find_receiver() const;

    void _process_modification() override;
    AXIS_CONFIGURATION_WARNINGS(modifier_warnings)

    // For AxisMocapRecorder (not bound): the rig and the pose written by the last pass.
    const axis::TargetSkeleton& target_skeleton() const { return target; }
    const axis::TargetPose& last_pose() const { return output; }
    const axis::Retargeter& retargeter() const { return rt; }
    // Seconds (steady clock) of the stream moment the last pose shows, and its BVH frame_index.
    double last_pose_time() const { return pose_time; }
    uint32_t last_frame_index() const { return pose_frame_index; }
    // Bumps whenever the rig description (bones, names, rests) is rebuilt.
    uint64_t get_setup_revision() const { return setup_revision; }

  protected:
    static void _bind_methods();
    void _notification(int p_what);

  private:
    bool ensure_setup(Skeleton3D* p_skeleton, AxisMocapReceiver* p_receiver);
    void invalidate() { configured = false; }

    NodePath receiver_path;
    int avatar_index = 0;
    String avatar_name;
    Ref<MocapSkeleton> mocap_skeleton;

    // What the current setup was built from; a change of any of them rebuilds.
    bool configured = false;
    ObjectID configured_skeleton;
    uint64_t configured_skeleton_version = 0;
    uint64_t configured_mapping_revision = 0;
    uint64_t configured_source_revision = 0;
    uint64_t setup_revision = 0;

    axis::TargetSkeleton target;
    axis::SourceSkeleton source;
    axis::Retargeter rt;
    axis::SourcePose incoming_pose; // newest frame from the receiver's mailbox
    axis::PoseStream stream;        // filtering and render-time resampling
    axis::TargetPose output;

    int64_t last_avatar = -1;
    bool pose_valid = false;
    double pose_time = 0.0;
    uint32_t pose_frame_index = 0;
};

} // namespace godot
