#include "axis_mocap_prop_3d.h"

#include "assign_changed.h"
#include "axis_mocap_receiver.h"
#include "bind_macros.h"
#include "node_path_target.h"

#include <godot_cpp/core/class_db.hpp>

using namespace godot;

void AxisMocapProp3D::set_receiver(const NodePath& p_path) {
    if (axis_godot::assign_changed(receiver_path, p_path)) {
        update_configuration_warnings();
    }
}

AxisMocapReceiver* AxisMocapProp3D::find_receiver() const {
    return axis_godot::node_path_target<AxisMocapReceiver>(*this, receiver_path);
}

void AxisMocapProp3D::follow() {
    AxisMocapReceiver* receiver = find_receiver();
    Transform3D t;
    // A body missing from the newest frame keeps its last transform (Axis Studio never says it
    // is gone); is_tracking() tells the two apart.
    tracking = receiver && receiver->rigid_body_transform(avatar, rigid_body_id, t);
    if (tracking) {
        set_transform(t);
    }
}

void AxisMocapProp3D::_notification(int p_what) {
    switch (p_what) {
    case NOTIFICATION_READY:
        set_process(true);
        break;
    case NOTIFICATION_PROCESS:
        follow();
        break;
    case NOTIFICATION_EXIT_TREE:
        tracking = false;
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
