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
