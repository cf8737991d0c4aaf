#include "axis_mocap_prop_3d.h"

#include "assign_changed.h"
#include "axis_mocap_receiver.h"
#include "bind_macros.h"
#include "node_path_target.h"

#include <godot_cpp/core/class_db.hpp>

using namespace godot;

void AxisMocapProp3D::set_receiver(const NodePath& p_path) {
    if (axis_godot::assign_changed(receiver_path, p_path)) {
        if (is_inside_tree()) {
            detach();
            attach();
        }
        update_configuration_warnings();
    }
}

AxisMocapReceiver* AxisMocapProp3D::find_receiver() const {
    return axis_godot::node_path_target<AxisMocapReceiver>(*this, receiver_path);
}

void AxisMocapProp3D::attach() {
    AxisMocapReceiver* receiver = find_receiver();
    if (receiver != nullptr) {
        receiver_id = ObjectID(receiver->get_instance_id());
        receiver->add_prop(*this);
    }
    // The receiver may enter the tree after the prop (a later sibling, or added by a script):
    // until then the prop looks for it each frame, as cheaply as the path lookup. With no path
    // there is nothing to look for until set_receiver().
    set_process(receiver == nullptr && !receiver_path.is_empty());
}

void AxisMocapProp3D::detach() {
    if (AxisMocapReceiver* receiver =
            Object::cast_to<AxisMocapReceiver>(ObjectDB::get_instance(uint64_t(receiver_id)))) {
        receiver->remove_prop(*this);
    }
    receiver_id = ObjectID();
    tracking = false;
}

void AxisMocapProp3D::receiver_detached() {
    receiver_id = ObjectID();
    tracking = false;
    set_process(is_inside_tree() && !receiver_path.is_empty());
}

void AxisMocapProp3D::receive_transform(const Transform3D* p_transform) {
    // A body missing from the newest frame keeps its last transform (Axis Studio never says it
    // is gone); is_tracking() tells the two apart.
    tracking = p_transform != nullptr;
    if (tracking) {
        set_transform(*p_transform);
    }
}

void AxisMocapProp3D::_notification(int p_what) {
    switch (p_what) {
    case NOTIFICATION_ENTER_TREE:
        attach();
        break;
    case NOTIFICATION_PROCESS:
        if (receiver_id.is_null()) {
            attach();
        }
        break;
    case NOTIFICATION_EXIT_TREE:
        detach();
        set_process(false);
        break;
    default:
        break;
    }
}

PackedStringArray AxisMocapProp3D::_get_configuration_warnings() const {
    PackedStringArray warnings = Node3D::_get_configuration_warnings();
    if (receiver_path.is_empty()) {
        warnings.push_back("Set \"receiver\" to the AxisMocapReceiver whose props this node follows.");
    } else if (is_inside_tree() && !find_receiver()) {
        warnings.push_back("\"receiver\" does not point at an AxisMocapReceiver.");
    }
    return warnings;
}

void AxisMocapProp3D::_bind_methods() {
    AXIS_BIND_METHOD(is_tracking);
    AXIS_BIND_PROPERTY_NODE_PATH(receiver, "path", "AxisMocapReceiver");
    AXIS_BIND_PROPERTY_RANGE(INT, avatar, "avatar", AxisMocapReceiver::avatar_index_hint());
    AXIS_BIND_PROPERTY(INT, rigid_body_id, "id");
}
