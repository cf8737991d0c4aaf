// AxisMocapReceiver's view of generation C props (rigid bodies) and foot grounding
// (protocol.md §2.4.1), in the same space as the bone transforms.
#include "axis_mocap_receiver.h"

#include "assign_changed.h"
#include "axis_mocap_prop_3d.h"
#include "bind_macros.h"
#include "core/protocol/gen_c_sections.h"
#include "core/retarget/prop_pose.h"
#include "godot_conversions.h"

#include <godot_cpp/core/class_db.hpp>

using namespace godot;
using axis_godot::to_godot;

namespace {

Transform3D body_transform(const axis::PropPose& p) {
    return Transform3D(Basis(to_godot(p.rotation)), to_godot(p.position));
}

} // namespace

void AxisMocapReceiver::set_simulator_prop(bool p_prop) {
    simulator_setting_changed(axis_godot::assign_changed(simulator_prop, p_prop));
}

TypedArray<Dictionary> AxisMocapReceiver::get_rigid_bodies(int p_avatar) const {
    TypedArray<Dictionary> result;
    if (p_avatar < 0 || !receiver->latest_bvh(uint32_t(p_avatar), scratch_bvh)) {
        return result;
    }
    const axis::GenCSections& s = scratch_bvh.gen_c;
    const axis::BoneTable& table = axis::bone_table(axis::SkeletonKind::AxisStudio);
    for (uint32_t i = 0; i < s.rigid_count; ++i) {
        const axis::RigidBody& b = s.rigid[i];
        Dictionary entry;
        entry["id"] = int64_t(b.id);
        entry["status"] = int64_t(b.status);
        const int joint = axis::studio_bone_joint(b.studio_bone);
        entry["bone"] = int64_t(joint);
        entry["bone_name"] = joint >= 0 ? to_godot(table.names[size_t(joint)]) : String();
        const Transform3D t = body_transform(axis::prop_pose(b));
        entry["position"] = t.origin;
        entry["rotation"] = t.basis.get_rotation_quaternion();
        entry["transform"] = t;
        entry["frame_index"] = int64_t(scratch_bvh.frame_index);
        result.push_back(entry);
    }
    return result;
}

PackedInt32Array AxisMocapReceiver::get_grounded_bones(int p_avatar) const {
    PackedInt32Array result;
    if (p_avatar < 0 || !receiver->latest_bvh(uint32_t(p_avatar), scratch_bvh)) {
        return result;
    }
    const axis::GenCSections& s = scratch_bvh.gen_c;
    for (uint32_t studio = 0; studio < 256; ++studio) {
        const int joint = s.grounded(studio) ? axis::studio_bone_joint(studio) : -1;
        if (joint >= 0) {
            result.push_back(joint);
        }
    }
    result.sort();
    return result;
}

void AxisMocapReceiver::add_prop(AxisMocapProp3D& p_prop) {
    const ObjectID id(p_prop.get_instance_id());
    for (const PropEntry& e : props) {
        if (e.id == id) {
            return;
        }
    }
    props.push_back({id, &p_prop}); // allocates when a prop registers, not per frame
}

void AxisMocapReceiver::remove_prop(AxisMocapProp3D& p_prop) {
    const ObjectID id(p_prop.get_instance_id());
    props.erase(std::remove_if(props.begin(), props.end(), [&](const PropEntry& e) { return e.id == id; }),
                props.end());
}

void AxisMocapReceiver::hand_prop_poses() {
    for (size_t i = 0; i < props.size();) {
        PropEntry& e = props[i];
        if (ObjectDB::get_instance(uint64_t(e.id)) != e.prop) {
            e = props.back(); // freed without leaving a tree: nothing to tell
            props.pop_back();
            continue;
        }
        // The feed's copy of the avatar's newest frame, made once for every consumer (modifiers,
        // XR trackers, props): the prop gets a pointer to its own body in it, nothing is copied.
        const int avatar = e.prop->get_avatar();
        const axis::PerformerFrame* frame = avatar >= 0 ? feed.latest(int64_t(avatar)) : nullptr;
        const axis::PropPose* body =
            frame != nullptr ? frame->props.find(e.prop->get_rigid_body_id()) : nullptr;
        const Transform3D transform = body != nullptr ? body_transform(*body) : Transform3D();
        e.prop->receive_transform(body != nullptr ? &transform : nullptr);
        ++i;
    }
}

void AxisMocapReceiver::detach_props() {
    for (const PropEntry& e : props) {
        if (ObjectDB::get_instance(uint64_t(e.id)) == e.prop) {
            e.prop->receiver_detached();
        }
    }
    props.clear();
}

void AxisMocapReceiver::bind_prop_methods() {
    AXIS_BIND_METHOD(get_rigid_bodies, "avatar");
    AXIS_BIND_METHOD(get_grounded_bones, "avatar");
    AXIS_BIND_PROPERTY(BOOL, simulator_prop, "enabled");
}
