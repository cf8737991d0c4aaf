// AxisMocapModifier3D: a SkeletonModifier3D (child of the driven Skeleton3D) that, in each
// modification pass, takes the newest frame of one avatar, retargets it through the core and
// writes the bone poses. The Skeleton3D blends the result by `influence` and skips it when inactive.
#pragma once

#include "axis_mocap_receiver.h"
#include "configuration_warnings.h"
#include "core/live/rig_driver.h"
#include "core/record/applied_pose.h"
#include "core/retarget/retargeter.h"
#include "mocap_skeleton.h"
#include "string_names.h"

#include <godot_cpp/classes/skeleton_modifier3d.hpp>
#include <godot_cpp/variant/node_path.hpp>

#include <algorithm>
#include <array>

namespace godot {

class AxisMocapModifier3D : public SkeletonModifier3D {
    GDCLASS(AxisMocapModifier3D, SkeletonModifier3D)

  public:
    void set_receiver(const NodePath& p_path);
    NodePath get_receiver() const { return receiver_path; }
    void set_avatar_index(int p_index) { avatar_index = std::max(0, p_index); }
    int get_avatar_index() const { return avatar_index; }
    void set_avatar_name(const String& p_name) { avatar_name = p_name; }
    String get_avatar_name() const { return avatar_name; }
    void set_mocap_skeleton(const Ref<MocapSkeleton>& p_skeleton);
    Ref<MocapSkeleton> get_mocap_skeleton() const { return mocap_skeleton; }

    void set_reset_undriven_bones(bool p_reset) {
        if (reset_undriven_bones == p_reset) {
            return;
        }
        reset_undriven_bones = p_reset;
        driver.setup_changed(); // the last result and the job were made under the other policy
    }
    bool get_reset_undriven_bones() const { return reset_undriven_bones; }
    void set_retarget_on_receive_thread(bool p_enabled) {
        if (retarget_on_receive_thread == p_enabled) {
            return;
        }
        retarget_on_receive_thread = p_enabled;
        driver.drop_job(); // now, not at the next pass (which may never come)
    }
    bool get_retarget_on_receive_thread() const { return retarget_on_receive_thread; }
    // The rig frame the retargeter uses, in words (read-only in the inspector).
    String get_detected_rig_frame() const { return detected_rig_frame; }
    // The rig's reference pose the retargeter uses and why, in words (read-only in the inspector),
    // e.g. "automatic T-pose (rest is an A-pose, arms 56° down)".
    String get_detected_reference() const { return detected_reference; }

    bool calibrate();
    bool has_pose() const { return pose_valid; }
    // Whether the last pass set a pose the receive thread had retargeted (retarget_on_receive_thread).
    bool is_retargeted_on_receive_thread() const {
        return pose_valid && last_route == axis::Route::ReceiveThread;
    }
    // Main thread: this modifier's own time per skeleton update, µs, averaged over the last
    // kProcessWindow updates (what driving this rig costs, without the engine's bone update).
    double get_process_time_usec() const;
    AxisMocapReceiver* find_receiver() const;

    void _process_modification() override;
    // The pass itself; _process_modification times it.
    void process_pose();
    AXIS_CONFIGURATION_WARNINGS(modifier_warnings)

    // For AxisMocapRecorder (not bound): one stream frame as this rig shows it (retargeted with
    // this modifier's mapping and settings, unfiltered, at its stream time). False until the
    // modifier is set up on its skeleton. Reuses `r_applied`'s storage.
    bool applied_pose(const axis::PerformerFrame& p_frame, axis::AppliedPose& r_applied);
    // The receiver and avatar this modifier follows (resolved now), or nullptr / -1.
    AxisMocapReceiver* followed_avatar(int64_t& r_avatar) const;

    ~AxisMocapModifier3D() override { driver.release(); }

  protected:
    static void _bind_methods();
    void _notification(int p_what);

  private:
    bool ensure_setup(Skeleton3D* p_skeleton, AxisMocapReceiver* p_receiver);
    void invalidate() { configured = false; }
    // The skeleton's transform in its model root: the Node3D chain up to the skeleton's owner
    // (the imported scene's root), identity for a skeleton without one.
    Transform3D skeleton_to_model(const Skeleton3D* p_skeleton) const;
    // Hands the chain to the retargeter and refreshes detected_rig_frame.
    void set_model_transform(const Transform3D& p_model);
    // A pose onto the skeleton: the bones the mapping drives, and the others only when
    // reset_undriven_bones is on (else they keep what animations and earlier modifiers set).
    void write_output(Skeleton3D* p_skeleton, const axis::TargetPose& p_pose);
    void pose_applied_now();
    // The rig parts the retarget reads (Retargeter::given_reads()) into `given`, for the driver.
    const axis::TargetPose* read_given(const Skeleton3D* p_skeleton);
    axis::UndrivenBones undriven_bones() const {
        return reset_undriven_bones ? axis::UndrivenBones::Reference : axis::UndrivenBones::Given;
    }

    NodePath receiver_path;
    mutable ObjectID receiver_cache; // find_receiver()'s last answer, while that node lives
    mutable AxisMocapReceiver* receiver_cached = nullptr;
    Skeleton3D* skeleton_cached = nullptr; // process_pose()'s get_skeleton(), until re-parented
    int avatar_index = 0;
    String avatar_name;
    Ref<MocapSkeleton> mocap_skeleton;
    bool reset_undriven_bones = false;
    bool retarget_on_receive_thread = true;
    String detected_rig_frame;
    String detected_reference;
    Transform3D configured_model_transform;

    // What the current setup was built from; a change of any of them rebuilds.
    bool configured = false;
    ObjectID configured_skeleton;
    ObjectID configured_receiver;
    uint64_t configured_skeleton_version = 0;
    uint64_t configured_mapping_revision = 0;
    uint64_t configured_source_revision = 0;
    uint64_t setup_revision = 0;

    axis::TargetSkeleton target;
    axis::SourceSkeleton source;
    axis::Retargeter rt;
    // Which route each frame takes to the bones (the receive thread's retarget, or this thread's).
    axis::RigDriver driver;
    axis::TargetPose given; // read_given()'s buffer

    static constexpr uint64_t kProcessWindow = 64;
    std::array<int64_t, kProcessWindow> process_ns{};
    int64_t process_ns_sum = 0;
    uint64_t process_updates = 0;
    bool pose_valid = false;
    axis::Route last_route = axis::Route::None;
};

} // namespace godot
