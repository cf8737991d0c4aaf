#include "axis_mocap_prop_3d.h"

#include "axis_mocap_receiver.h"

#include <godot_cpp/core/class_db.hpp>

using namespace godot;

void AxisMocapProp3D::set_receiver(const NodePath& p_path) {
    receiver_path = p_path;
    update_configuration_warnings();
}

AxisMocapReceiver* AxisMocapProp3D::find_receiver() const {
    if (receiver_path.is_empty() || !is_inside_tree()) {
        return nullptr;
    }
    return Object::cast_to<AxisMocapReceiver>(get_node_or_null(receiver_path));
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
    ClassDB::bind_method(D_METHOD("set_receiver", "path"), &AxisMocapProp3D::set_receiver);
    ClassDB::bind_method(D_METHOD("get_receiver"), &AxisMocapProp3D::get_receiver);
    ClassDB::bind_method(D_METHOD("set_avatar", "avatar"), &AxisMocapProp3D::set_avatar);
    ClassDB::bind_method(D_METHOD("get_avatar"), &AxisMocapProp3D::get_avatar);
    ClassDB::bind_method(D_METHOD("set_rigid_body_id", "id"), &AxisMocapProp3D::set_rigid_body_id);
    ClassDB::bind_method(D_METHOD("get_rigid_body_id"), &AxisMocapProp3D::get_rigid_body_id);
    ClassDB::bind_method(D_METHOD("is_tracking"), &AxisMocapProp3D::is_tracking);
    ADD_PROPERTY(PropertyInfo(Variant::NODE_PATH, "receiver", PROPERTY_HINT_NODE_PATH_VALID_TYPES,
                              "AxisMocapReceiver"),
                 "set_receiver", "get_receiver");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "avatar", PROPERTY_HINT_RANGE, "0,63"), "set_avatar",
                 "get_avatar");
    ADD_PROPERTY(PropertyInfo(Variant::INT, "rigid_body_id"), "set_rigid_body_id", "get_rigid_body_id");
}
