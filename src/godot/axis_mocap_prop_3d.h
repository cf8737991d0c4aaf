// AxisMocapProp3D: a Node3D that follows one rigid body (a prop tracked by Axis Studio, sent in
// generation C frames) of an AxisMocapReceiver, in the receiver's space. The receiver hands it its
// body once per process frame (AxisMocapReceiver::hand_prop_poses); the prop reads nothing itself.
#pragma once

#include <godot_cpp/classes/node3d.hpp>
#include <godot_cpp/core/object_id.hpp>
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

    // For AxisMocapReceiver (not bound), main thread.
    // Once per process frame from the receiver the prop is registered with: the transform of this
    // prop's body in the avatar's newest frame, or nullptr when that frame does not carry it (or
    // there is none).
    void receive_transform(const Transform3D* p_transform);
    // The receiver leaves the tree or goes away: look for one again each frame until one is found.
    void receiver_detached();

  protected:
    static void _bind_methods();
    void _notification(int p_what);

  private:
    AxisMocapReceiver* find_receiver() const;
    // Registers with the receiver at receiver_path; until there is one, looks each process frame.
    void attach();
    void detach();

    NodePath receiver_path;
    int avatar = 0;
    int rigid_body_id = 1;
    bool tracking = false;
    ObjectID receiver_id; // the receiver registered with; an id, as either may be freed first
};

} // namespace godot
