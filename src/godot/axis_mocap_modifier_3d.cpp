#include "axis_mocap_modifier_3d.h"

#include "core/net/frame_info.h"
#include "godot_conversions.h"

#include <godot_cpp/classes/skeleton3d.hpp>
#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/variant/utility_functions.hpp>

using namespace godot;
using axis_godot::to_godot;

void AxisMocapModifier3D::set_receiver(const NodePath& p_path) {
    receiver_path = p_path;
    invalidate();
    update_configuration_warnings();
}

void AxisMocapModifier3D::set_mocap_skeleton(const Ref<MocapSkeleton>& p_skeleton) {
    // An edit of the mapping can make it valid or invalid: re-check the warnings on each change.
    const Callable recheck = callable_mp(static_cast<Node*>(this), &Node::update_configuration_warnings);
    if (mocap_skeleton.is_valid() && mocap_skeleton->is_connected("changed", recheck)) {
        mocap_skeleton->disconnect("changed", recheck);
    }
    mocap_skeleton = p_skeleton;
    if (mocap_skeleton.is_valid()) {
        mocap_skeleton->connect("changed", recheck);
    }
    invalidate();
    update_configuration_warnings();
}

AxisMocapReceiver* AxisMocapModifier3D::find_receiver() const {
    if (receiver_path.is_empty() || !is_inside_tree()) {
        return nullptr;
    }
    return Object::cast_to<AxisMocapReceiver>(get_node_or_null(receiver_path));
}

bool AxisMocapModifier3D::ensure_setup(Skeleton3D* p_skeleton, AxisMocapReceiver* p_receiver) {
    const bool fresh = configured && configured_skeleton == ObjectID(p_skeleton->get_instance_id()) &&
                       configured_skeleton_version == p_skeleton->get_version() &&
                       configured_mapping_revision == mocap_skeleton->get_revision() &&
                       configured_source_revision == p_receiver->get_source_revision() &&
                       target.size() == p_skeleton->get_bone_count();
    if (fresh) {
        return true;
    }
    configured = true; // also when it fails: retry only after something changes, not every frame
    configured_skeleton = ObjectID(p_skeleton->get_instance_id());
    configured_skeleton_version = p_skeleton->get_version();
    configured_mapping_revision = mocap_skeleton->get_revision();
    configured_source_revision = p_receiver->get_source_revision();
    ++setup_revision;

    target = axis_godot::target_from_skeleton(*p_skeleton);
    source = p_receiver->source_skeleton();
    output.resize(target.size());
    String error;
    if (!mocap_skeleton->configure(rt, source, target, &error)) {
        UtilityFunctions::push_warning("AxisMocapModifier3D: ", error);
        target = axis::TargetSkeleton();
        output.resize(0);
        return false;
    }
    if (!error.is_empty()) {
        UtilityFunctions::push_warning("AxisMocapModifier3D: ", error);
    }
    axis::OneEuroParams filter_params;
    filter_params.min_cutoff = float(mocap_skeleton->get_filter_min_cutoff());
    filter_params.beta = float(mocap_skeleton->get_filter_beta());
    stream.configure(filter_params, mocap_skeleton->get_filter_enabled(),
                     mocap_skeleton->get_interpolation_delay());
    return true;
}

void AxisMocapModifier3D::_process_modification() {
    Skeleton3D* skeleton = get_skeleton();
    AxisMocapReceiver* receiver = find_receiver();
    if (skeleton == nullptr || receiver == nullptr || mocap_skeleton.is_null()) {
        pose_valid = false;
        return;
    }
    if (!ensure_setup(skeleton, receiver) || target.size() == 0) {
        pose_valid = false;
        return;
    }
    const int64_t avatar = receiver->resolve_avatar(avatar_index, avatar_name);
    if (avatar != last_avatar) {
        last_avatar = avatar;
        stream.reset();
    }
    axis::FrameInfo info;
    uint32_t frame_index = 0;
    if (!receiver->latest_pose(avatar, incoming_pose, &info, &frame_index)) {
        pose_valid = false;
        return;
    }
    if (stream.offer(source, info.sequence, double(info.receive_ns) * 1e-9, incoming_pose)) {
        pose_frame_index = frame_index;
    }
    const axis::SourcePose& shown = stream.sample(source, double(axis::monotonic_ns()) * 1e-9, pose_time);
    rt.retarget(shown, output);
    const int count = target.size();
    for (int b = 0; b < count; ++b) {
        skeleton->set_bone_pose_rotation(b, to_godot(output.local[size_t(b)].rotation));
        if (rt.drives_position(b)) {
            skeleton->set_bone_pose_position(b, to_godot(output.local[size_t(b)].position));
        }
    }
    pose_valid = true;
    emit_signal("pose_applied");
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
    if (p_what == NOTIFICATION_EXIT_TREE) {
        pose_valid = false;
        invalidate();
    } else if (p_what == NOTIFICATION_ENTER_TREE) {
        update_configuration_warnings(); // the receiver path resolves only inside the tree
    }
}

void AxisMocapModifier3D::_bind_methods() {
    ClassDB::bind_method(D_METHOD("set_receiver", "path"), &AxisMocapModifier3D::set_receiver);
    ClassDB::bind_method(D_METHOD("get_receiver"), &AxisMocapModifier3D::get_receiver);
    ClassDB::bind_method(D_METHOD("set_avatar_index", "index"), &AxisMocapModifier3D::set_avatar_index);
    ClassDB::bind_method(D_METHOD("get_avatar_index"), &AxisMocapModifier3D::get_avatar_index);
    ClassDB::bind_method(D_METHOD("set_avatar_name", "name"), &AxisMocapModifier3D::set_avatar_name);
    ClassDB::bind_method(D_METHOD("get_avatar_name"), &AxisMocapModifier3D::get_avatar_name);
    ClassDB::bind_method(D_METHOD("set_mocap_skeleton", "mocap_skeleton"),
                         &AxisMocapModifier3D::set_mocap_skeleton);
    ClassDB::bind_method(D_METHOD("get_mocap_skeleton"), &AxisMocapModifier3D::get_mocap_skeleton);
    ClassDB::bind_method(D_METHOD("calibrate"), &AxisMocapModifier3D::calibrate);
    ClassDB::bind_method(D_METHOD("has_pose"), &AxisMocapModifier3D::has_pose);
    // The Scene dock calls the virtual; this makes the same list readable from scripts and tests.
    ClassDB::bind_method(D_METHOD("get_configuration_warnings"), &AxisMocapModifier3D::get_configuration_warnings);

    ADD_PROPERTY(PropertyInfo(Variant::NODE_PATH, "receiver", PROPERTY_HINT_NODE_PATH_VALID_TYPES,
                              "AxisMocapReceiver"),
                 "set_receiver", "get_receiver");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "avatar_index", PROPERTY_HINT_RANGE, "0,31"), "set_avatar_index",
                 "get_avatar_index");
    ADD_PROPERTY(PropertyInfo(Variant::STRING, "avatar_name"), "set_avatar_name", "get_avatar_name");
    ADD_PROPERTY(
        PropertyInfo(Variant::OBJECT, "mocap_skeleton", PROPERTY_HINT_RESOURCE_TYPE, "MocapSkeleton"),
        "set_mocap_skeleton", "get_mocap_skeleton");

    ADD_SIGNAL(MethodInfo("pose_applied"));
}
