// AxisMocapProp3D: a Node3D that follows one rigid body (a prop tracked by Axis Studio, sent in
// generation C frames) of an AxisMocapReceiver, in the receiver's space.
#pragma once

#include <godot_cpp/classes/node3d.hpp>
#include <godot_cpp/variant/node_path.hpp>
#include <godot_cpp/variant/packed_string_array.hpp>

#include <algorithm>

namespace godot {

class AxisMocapReceiver;

class AxisMocapProp3D : public Node3D {
    GDCLASS(AxisMocapProp3D, Node3D)

  public:
    void set_receiver(const NodePath& p_path);
    NodePath get_receiver() const { return receiver_path; }
    void set_avatar(int p_avatar) { avatar = std::max(0, p_avatar); }
    int get_avatar() const { return avatar; }
    void set_rigid_body_id(int p_id) { rigid_body_id = p_id; }
    int get_rigid_body_id() const { return rigid_body_id; }
    bool is_tracking() const { return tracking; }

    PackedStringArray _get_configuration_warnings() const override;

  protected:
    static void _bind_methods();
    void _notification(int p_what);

  private:
    AxisMocapReceiver* find_receiver() const;
    void follow();

    NodePath receiver_path;
    int avatar = 0;
    int rigid_body_id = 1;
    bool tracking = false;
};

} // namespace godot
