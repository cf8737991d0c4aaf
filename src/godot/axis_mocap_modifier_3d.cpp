#include "axis_mocap_modifier_3d.h"

#include "assign_changed.h"
#include "bind_macros.h"
#include "core/base/clock.h"
#include "godot_conversions.h"
#include "node_path_target.h"

#include <godot_cpp/classes/skeleton3d.hpp>
#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/variant/utility_functions.hpp>

using namespace godot;
using axis_godot::to_godot;

void AxisMocapModifier3D::set_receiver(const NodePath& p_path) {
    if (!axis_godot::assign_changed(receiver_path, p_path)) {
        return; // nothing to rebuild
    }
    receiver_cache = ObjectID();
    invalidate();
    update_configuration_warnings();
}

void AxisMocapModifier3D::set_mocap_skeleton(const Ref<MocapSkeleton>& p_skeleton) {
    if (mocap_skeleton == p_skeleton) {
        return; // nothing to rebuild
    }
    // An edit of the mapping can make it valid or invalid: re-check the warnings on each change.
    const Callable recheck = callable_mp(static_cast<Node*>(this), &Node::update_configuration_warnings);
    if (mocap_skeleton.is_valid() && mocap_skeleton->is_connected(AXIS_NAME(changed), recheck)) {
        mocap_skeleton->disconnect(AXIS_NAME(changed), recheck);
    }
    mocap_skeleton = p_skeleton;
    if (mocap_skeleton.is_valid()) {
        mocap_skeleton->connect(AXIS_NAME(changed), recheck);
    }
    invalidate();
    update_configuration_warnings();
}

AxisMocapReceiver* AxisMocapModifier3D::find_receiver() const {
    // Resolving the path walks the tree by name; once per tree entry (or path change) is enough.
    // A path change clears the cache. The ObjectID check catches a freed receiver; a receiver moved
    // elsewhere in the tree keeps being used, as Godot's own NodePath properties (RemoteTransform3D) do.
    if (receiver_cache.is_valid() && is_inside_tree() && ObjectDB::get_instance(receiver_cache) != nullptr) {
        return receiver_cached;
    }
    receiver_cached = axis_godot::node_path_target<AxisMocapReceiver>(*this, receiver_path);
    receiver_cache = receiver_cached ? ObjectID(receiver_cached->get_instance_id()) : ObjectID();
    return receiver_cached;
}

Transform3D AxisMocapModifier3D::skeleton_to_model(const Skeleton3D* p_skeleton) const {
    const Node* root = p_skeleton->get_owner();
    if (root == nullptr || !root->is_ancestor_of(const_cast<Skeleton3D*>(p_skeleton))) {
        return Transform3D();
    }
    Transform3D chain;
    for (const Node* node = p_skeleton; node != nullptr && node != root; node = node->get_parent()) {
        if (const Node3D* spatial = Object::cast_to<Node3D>(node)) {
            chain = spatial->get_transform() * chain;
        }
    }
    return chain;
}

void AxisMocapModifier3D::set_model_transform(const Transform3D& p_model) {
    driver.setup_changed(); // the job holds a copy of the retargeter
    configured_model_transform = p_model;
    rt.set_model_transform(axis_godot::to_core(p_model));
    detected_rig_frame = axis_godot::to_godot(rt.rig_frame().description);
    // The automatic T-pose follows the rig frame: refreshed with it.
    detected_reference = axis_godot::to_godot(rt.reference_description());
}

bool AxisMocapModifier3D::ensure_setup(Skeleton3D* p_skeleton, AxisMocapReceiver* p_receiver) {
    const Transform3D model = skeleton_to_model(p_skeleton);
    if (configured && target.size() > 0 && model != configured_model_transform) {
        // Only the node chain moved (e.g. the armature was rotated): a new frame, same setup.
        set_model_transform(model);
    }
    // Skeleton3D bumps its version when bones are added, renamed or cleared: with the same
    // version, the bone count is the one set up (each engine call here costs, every frame).
    // The receiver too: another one at the path (the old one freed) has its own source skeleton,
    // whose revision may read the same, and its own rig table.
    const bool fresh = configured && configured_skeleton == ObjectID(p_skeleton->get_instance_id()) &&
                       configured_receiver == ObjectID(p_receiver->get_instance_id()) &&
                       configured_skeleton_version == p_skeleton->get_version() &&
                       configured_mapping_revision == mocap_skeleton->get_revision() &&
                       configured_source_revision == p_receiver->get_source_revision();
    if (fresh) {
        return true;
    }
    configured = true; // also when it fails: retry only after something changes, not every frame
    configured_skeleton = ObjectID(p_skeleton->get_instance_id());
    configured_receiver = ObjectID(p_receiver->get_instance_id());
    configured_skeleton_version = p_skeleton->get_version();
    configured_mapping_revision = mocap_skeleton->get_revision();
    configured_source_revision = p_receiver->get_source_revision();
    ++setup_revision;
    driver.setup_changed();

    target = axis_godot::target_from_skeleton(*p_skeleton);
    source = p_receiver->source_skeleton();
    String error;
    if (!mocap_skeleton->configure(rt, source, target, &error)) {
        UtilityFunctions::push_warning("AxisMocapModifier3D: ", error);
        target = axis::TargetSkeleton();
        return false;
    }
    if (!error.is_empty()) {
        UtilityFunctions::push_warning("AxisMocapModifier3D: ", error);
    }
    set_model_transform(model);
    axis::OneEuroParams filter;
    filter.min_cutoff = float(mocap_skeleton->get_filter_min_cutoff());
    filter.beta = float(mocap_skeleton->get_filter_beta());
    driver.configure(target.size(), filter, mocap_skeleton->get_filter_enabled(),
                     mocap_skeleton->get_interpolation_delay());
    given.resize(target.size());
    return true;
}

void AxisMocapModifier3D::_process_modification() {
    const int64_t start = axis::monotonic_ns();
    process_pose();
    const int64_t ns = axis::monotonic_ns() - start;
    // A window, not an exponential average: a setup pass (hundreds of µs) leaves it after
    // kProcessWindow updates instead of lingering in the figure.
    int64_t& slot = process_ns[size_t(process_updates % kProcessWindow)];
    process_ns_sum += ns - slot;
    slot = ns;
    ++process_updates;
}

double AxisMocapModifier3D::get_process_time_usec() const {
    const uint64_t count = std::min<uint64_t>(process_updates, kProcessWindow);
    return count == 0 ? 0.0 : double(process_ns_sum) * 1e-3 / double(count);
}

void AxisMocapModifier3D::process_pose() {
    // The skeleton running this pass is our parent: alive, and the same until we are re-parented.
    if (skeleton_cached == nullptr) {
        skeleton_cached = get_skeleton();
    }
    Skeleton3D* skeleton = skeleton_cached;
    AxisMocapReceiver* receiver = find_receiver();
    if (skeleton == nullptr || receiver == nullptr || mocap_skeleton.is_null()) {
        pose_valid = false;
        return;
    }
    if (!ensure_setup(skeleton, receiver) || target.size() == 0) {
        pose_valid = false;
        return;
    }
    axis::DriveInput in;
    in.source = receiver;
    in.avatar = receiver->resolve_avatar(avatar_index, avatar_name);
    in.skeleton = &source;
    in.retargeter = &rt;
    in.undriven = undriven_bones();
    in.receive_thread = retarget_on_receive_thread;
    in.given = read_given(skeleton);
    in.now_ns = axis::monotonic_ns();
    const axis::RigDriver::Drive drive = driver.drive(in);
    last_route = drive.route;
    if (drive.pose == nullptr) {
        pose_valid = false;
        return;
    }
    // Skeleton3D restores the unmodified pose after every update: written each pass, either route.
    write_output(skeleton, *drive.pose);
    pose_applied_now();
}

const axis::TargetPose* AxisMocapModifier3D::read_given(const Skeleton3D* p_skeleton) {
    // Undriven bones keep the rig's current pose (animations, earlier modifiers), and the driven
    // bones below them are computed against it: read only the parts that matter (few on a humanoid).
    if (!rt.reads_given(undriven_bones())) {
        return nullptr;
    }
    axis_godot::pose_from_skeleton(*p_skeleton, rt.given_reads(), given);
    return &given;
}

void AxisMocapModifier3D::pose_applied_now() {
    pose_valid = true;
    // A ptrcall asking first is cheaper than a vararg emit that finds nobody (the usual case).
    if (has_connections(AXIS_NAME(pose_applied))) {
        emit_signal(AXIS_NAME(pose_applied));
    }
}

AxisMocapReceiver* AxisMocapModifier3D::followed_avatar(int64_t& r_avatar) const {
    AxisMocapReceiver* receiver = find_receiver();
    r_avatar = receiver ? receiver->resolve_avatar(avatar_index, avatar_name) : -1;
    return receiver;
}

bool AxisMocapModifier3D::applied_pose(const axis::PerformerFrame& p_frame, axis::AppliedPose& r_applied) {
    Skeleton3D* skeleton = get_skeleton();
    AxisMocapReceiver* receiver = find_receiver();
    if (skeleton == nullptr || receiver == nullptr || mocap_skeleton.is_null() ||
        !ensure_setup(skeleton, receiver) || target.size() == 0) {
        return false;
    }
    const size_t count = size_t(target.size());
    r_applied.skeleton = &target;
    r_applied.setup_revision = setup_revision;
    r_applied.time_s = p_frame.receive_s();
    r_applied.frame_index = p_frame.frame_index;
    r_applied.timecode = p_frame.timecode;
    if (r_applied.pose.local.size() != count) {
        r_applied.pose.resize(int(count));
        r_applied.carries_position.assign(count, 0);
    }
    rt.retarget(p_frame.pose, r_applied.pose);
    for (size_t b = 0; b < count; ++b) {
        r_applied.carries_position[b] = rt.drives_position(int(b)) ? 1 : 0;
    }
    return true;
}

void AxisMocapModifier3D::write_output(Skeleton3D* p_skeleton, const axis::TargetPose& p_pose) {
    const int count = std::min(target.size(), int(p_pose.local.size()));
    for (int b = 0; b < count; ++b) {
        const axis::BoneTransform& local = p_pose.local[size_t(b)];
        if (rt.drives_rotation(b)) {
            p_skeleton->set_bone_pose_rotation(b, to_godot(local.rotation));
            if (rt.drives_position(b)) {
                p_skeleton->set_bone_pose_position(b, to_godot(local.position));
            }
        } else if (reset_undriven_bones) {
            p_skeleton->set_bone_pose_rotation(b, to_godot(local.rotation));
            p_skeleton->set_bone_pose_position(b, to_godot(local.position));
            p_skeleton->set_bone_pose_scale(b, to_godot(local.scale));
        }
    }
}

bool AxisMocapModifier3D::calibrate() {
    Skeleton3D* skeleton = get_skeleton();
    AxisMocapReceiver* receiver = find_receiver();
    ERR_FAIL_NULL_V_MSG(skeleton, false, "AxisMocapModifier3D.calibrate: not a child of a Skeleton3D.");
    ERR_FAIL_NULL_V_MSG(receiver, false, "AxisMocapModifier3D.calibrate: receiver not found.");
    ERR_FAIL_COND_V_MSG(mocap_skeleton.is_null(), false, "AxisMocapModifier3D.calibrate: no mocap_skeleton.");
    const int64_t avatar = receiver->resolve_avatar(avatar_index, avatar_name);
    if (avatar < 0) {
        return false;
    }
    return mocap_skeleton->calibrate(receiver, int(avatar), skeleton);
}

void AxisMocapModifier3D::_notification(int p_what) {
    if (p_what == NOTIFICATION_EXIT_TREE || p_what == NOTIFICATION_ENTER_TREE) {
        receiver_cache = ObjectID(); // a relative path may name another node from the new place
    }
    if (p_what == NOTIFICATION_ENTER_TREE || p_what == NOTIFICATION_EXIT_TREE ||
        p_what == NOTIFICATION_PARENTED || p_what == NOTIFICATION_UNPARENTED) {
        skeleton_cached = nullptr;
    }
    if (p_what == NOTIFICATION_EXIT_TREE) {
        pose_valid = false;
        invalidate();
        driver.release(); // the receive thread stops working for a rig out of the tree
    } else if (p_what == NOTIFICATION_ENTER_TREE) {
        update_configuration_warnings(); // the receiver path resolves only inside the tree
    }
}

void AxisMocapModifier3D::_bind_methods() {
    // get_configuration_warnings: the Scene dock calls the virtual; this makes the same list
    // readable from scripts and tests.
    AXIS_BIND_METHODS(get_detected_rig_frame, get_detected_reference, calibrate, has_pose,
                      is_retargeted_on_receive_thread, get_process_time_usec, get_configuration_warnings);

    AXIS_BIND_PROPERTY_NODE_PATH(receiver, "path", "AxisMocapReceiver");
    AXIS_BIND_PROPERTY_RANGE(INT, avatar_index, "index", AxisMocapReceiver::avatar_index_hint());
    AXIS_BIND_PROPERTY(STRING, avatar_name, "name");
    AXIS_BIND_PROPERTY(OBJECT, mocap_skeleton, "mocap_skeleton", PROPERTY_HINT_RESOURCE_TYPE,
                       "MocapSkeleton");
    AXIS_BIND_PROPERTY(BOOL, reset_undriven_bones, "reset");
    AXIS_BIND_PROPERTY(BOOL, retarget_on_receive_thread, "enabled");
    ADD_PROPERTY(PropertyInfo(Variant::STRING, "detected_rig_frame", PROPERTY_HINT_NONE, "",
                              PROPERTY_USAGE_EDITOR | PROPERTY_USAGE_READ_ONLY),
                 "", "get_detected_rig_frame");
    ADD_PROPERTY(PropertyInfo(Variant::STRING, "detected_reference", PROPERTY_HINT_NONE, "",
                              PROPERTY_USAGE_EDITOR | PROPERTY_USAGE_READ_ONLY),
                 "", "get_detected_reference");

    AXIS_ADD_SIGNAL(pose_applied);
}
