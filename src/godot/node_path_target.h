// What a NodePath property of a node points at, as the class the property expects: the one lookup
// the modifier's receiver, the prop's receiver and the recorder's modifier and player share.
#pragma once

#include <godot_cpp/classes/node.hpp>
#include <godot_cpp/variant/node_path.hpp>

namespace axis_godot {

// nullptr while p_path is empty or p_from is outside the tree (paths resolve only inside it), and
// when no node of class T is there.
template <typename T> T* node_path_target(const godot::Node& p_from, const godot::NodePath& p_path) {
    if (p_path.is_empty() || !p_from.is_inside_tree()) {
        return nullptr;
    }
    return godot::Object::cast_to<T>(p_from.get_node_or_null(p_path));
}

} // namespace axis_godot
