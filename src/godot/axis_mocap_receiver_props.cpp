// AxisMocapReceiver's view of generation C props (rigid bodies) and foot grounding
// (protocol.md §2.4.1), in the same space as the bone transforms.
#include "axis_mocap_receiver.h"

#include "assign_changed.h"
#include "bind_macros.h"
#include "core/protocol/gen_c_sections.h"
#include "core/retarget/axis_space.h"
#include "godot_conversions.h"

#include <godot_cpp/core/class_db.hpp>

using namespace godot;
using axis_godot::to_godot;

namespace {

Transform3D body_transform(const axis::RigidBody& b) {
    glm::quat q = axis::axis_to_godot_rotation(b.rotation);
    const float len = glm::length(q);
    q = len > 1e-6f ? q / len : glm::quat(1, 0, 0, 0); // the wire does not normalise it
    return Transform3D(Basis(to_godot(q)), to_godot(axis::axis_to_godot_position(b.position)));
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
        const Transform3D t = body_transform(b);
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

bool AxisMocapReceiver::rigid_body_transform(int64_t p_avatar, int32_t p_id, Transform3D& r_transform) const {
    if (p_avatar < 0 || !receiver->latest_bvh(uint32_t(p_avatar), scratch_bvh)) {
        return false;
    }
    const axis::GenCSections& s = scratch_bvh.gen_c;
    for (uint32_t i = 0; i < s.rigid_count; ++i) {
        if (s.rigid[i].id == p_id) {
            r_transform = body_transform(s.rigid[i]);
            return true;
        }
    }
    return false;
}

void AxisMocapReceiver::bind_prop_methods() {
    AXIS_BIND_METHOD(get_rigid_bodies, "avatar");
    AXIS_BIND_METHOD(get_grounded_bones, "avatar");
    AXIS_BIND_PROPERTY(BOOL, simulator_prop, "enabled");
}
