#include "configuration_warnings.h"

#include "axis_mocap_modifier_3d.h"
#include "axis_mocap_receiver.h"
#include "axis_mocap_recorder.h"

#include <godot_cpp/classes/animation_player.hpp>
#include <godot_cpp/classes/file_access.hpp>
#include <godot_cpp/classes/skeleton3d.hpp>

namespace godot {

namespace {

// Node paths resolve only inside the tree; outside it (a scene being built) nothing is claimed.
template <typename T> bool points_at(const Node& p_node, const NodePath& p_path) {
    return !p_node.is_inside_tree() || Object::cast_to<T>(p_node.get_node_or_null(p_path)) != nullptr;
}

} // namespace

PackedStringArray modifier_warnings(const AxisMocapModifier3D& p_modifier) {
    PackedStringArray warnings;
    // The missing Skeleton3D parent is SkeletonModifier3D's own warning.
    const NodePath receiver = p_modifier.get_receiver();
    if (receiver.is_empty()) {
        warnings.push_back("No receiver: set \"receiver\" to the AxisMocapReceiver whose performer this rig "
                           "follows.");
    } else if (!points_at<AxisMocapReceiver>(p_modifier, receiver)) {
        warnings.push_back("\"receiver\" (" + String(receiver) + ") is not an AxisMocapReceiver.");
    }
    const Ref<MocapSkeleton> mapping = p_modifier.get_mocap_skeleton();
    if (mapping.is_null()) {
        warnings.push_back("No mocap_skeleton: create a MocapSkeleton resource and press \"Auto-map\" in the "
                           "mapping table.");
        return warnings;
    }
    const PackedStringArray problems = mapping->validate(p_modifier.get_skeleton());
    if (!problems.is_empty()) {
        String text = "The bone mapping is invalid: " + problems[0];
        if (problems.size() > 1) {
            text += " (and " + String::num_int64(problems.size() - 1) + " more; see the mapping table)";
        }
        warnings.push_back(text);
    }
    return warnings;
}

PackedStringArray receiver_warnings(const AxisMocapReceiver& p_receiver) {
    PackedStringArray warnings;
    if (p_receiver.get_simulate()) {
        const String file = p_receiver.get_simulator_file();
        if (!file.is_empty() && !FileAccess::file_exists(file)) {
            warnings.push_back("\"simulator_file\" (" + file +
                               ") does not exist: the simulator cannot start.");
        }
        return warnings; // no socket: host and port are not used
    }
    const bool tcp = p_receiver.get_transport() == AxisMocapReceiver::TRANSPORT_TCP;
    if (p_receiver.get_port() == 0) {
        warnings.push_back(
            tcp ? String("Port 0: TCP needs the port of Axis Studio's broadcast (usually 7001).")
                : String("Port 0 binds a random free port; Axis Studio needs a fixed destination "
                         "port (usually 7004)."));
    }
    if (p_receiver.get_host().strip_edges().is_empty()) {
        warnings.push_back(tcp ? String("No host: set the address of the computer running Axis Studio.")
                               : String("No host: set the local address to listen on (0.0.0.0 for all)."));
    }
    return warnings;
}

PackedStringArray recorder_warnings(const AxisMocapRecorder& p_recorder) {
    PackedStringArray warnings;
    const NodePath modifier = p_recorder.get_modifier();
    if (modifier.is_empty()) {
        warnings.push_back("No modifier: set \"modifier\" to the AxisMocapModifier3D to record.");
    } else if (!points_at<AxisMocapModifier3D>(p_recorder, modifier)) {
        warnings.push_back("\"modifier\" (" + String(modifier) + ") is not an AxisMocapModifier3D.");
    }
    const NodePath player = p_recorder.get_animation_player();
    if (player.is_empty()) {
        warnings.push_back("No animation_player: set the AnimationPlayer that receives the takes.");
    } else if (!points_at<AnimationPlayer>(p_recorder, player)) {
        warnings.push_back("\"animation_player\" (" + String(player) + ") is not an AnimationPlayer.");
    }
    return warnings;
}

} // namespace godot
