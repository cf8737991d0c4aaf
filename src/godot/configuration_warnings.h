// What each node's configuration warning says (the yellow sign in the Scene dock). One home for
// the rules, so the node classes only forward _get_configuration_warnings() here and call
// update_configuration_warnings() when a cause changes.
#pragma once

#include <godot_cpp/variant/packed_string_array.hpp>

namespace godot {

class AxisMocapModifier3D;
class AxisMocapReceiver;
class AxisMocapRecorder;

PackedStringArray modifier_warnings(const AxisMocapModifier3D& p_modifier);
PackedStringArray receiver_warnings(const AxisMocapReceiver& p_receiver);
PackedStringArray recorder_warnings(const AxisMocapRecorder& p_recorder);

} // namespace godot

// In a node class: the Scene dock's virtual, answered by `m_rules` (one of the functions above),
// and the same list as a method scripts and tests can call (binding the virtual's own name would
// hide the override from the engine).
#define AXIS_CONFIGURATION_WARNINGS(m_rules)                                                                 \
    PackedStringArray _get_configuration_warnings() const override {                                         \
        return m_rules(*this);                                                                               \
    }                                                                                                        \
    PackedStringArray get_configuration_warnings() const {                                                   \
        return _get_configuration_warnings();                                                                \
    }
