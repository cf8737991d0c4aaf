// The receiver's relay over Godot's high-level multiplayer (core/relay, docs/protocol.md §8).
// Stage (relay_to_multiplayer): the receive thread turns every BVH frame into a pose packet
// (RelayOutbox); the main thread sends them with SceneMultiplayer.send_bytes, unreliable-ordered and
// several to a datagram, and the roster reliably on change and to every peer that connects. Viewer
// (TRANSPORT_MULTIPLAYER): SceneMultiplayer.peer_packet hands packets to the core receiver, which
// keeps only the authority's and feeds the rebuilt frames into the socket path's pipeline.
#include "assign_changed.h"
#include "axis_mocap_receiver.h"
#include "bind_macros.h"
#include "core/relay/relay_outbox.h"
#include "godot_conversions.h"

#include <godot_cpp/classes/multiplayer_peer.hpp>
#include <godot_cpp/classes/scene_multiplayer.hpp>
#include <godot_cpp/variant/utility_functions.hpp>

#include <algorithm>
#include <cstring>

using namespace godot;

namespace {

// The SceneMultiplayer of the node's tree, or null (not in a tree, or a custom MultiplayerAPI).
SceneMultiplayer* scene_multiplayer(const Node& p_node) {
    if (!p_node.is_inside_tree()) {
        return nullptr;
    }
    // Through ClassDB: Node.get_multiplayer() is a plain engine call; the Ref keeps the API alive for
    // the caller (the tree holds it too).
    const Variant api = const_cast<Node&>(p_node).call("get_multiplayer");
    return Object::cast_to<SceneMultiplayer>(static_cast<Object*>(api));
}

// A server with a real peer (not the OfflineMultiplayerPeer every tree starts with).
bool serving(SceneMultiplayer& p_mp) {
    Ref<MultiplayerPeer> peer = p_mp.get_multiplayer_peer();
    return peer.is_valid() && p_mp.is_server() && !peer->is_class("OfflineMultiplayerPeer") &&
           peer->get_connection_status() == MultiplayerPeer::CONNECTION_CONNECTED;
}

} // namespace

// Main thread.
void AxisMocapReceiver::set_relay_to_multiplayer(bool p_relay) {
    if (axis_godot::assign_changed(relay_to_multiplayer, p_relay)) {
        restart_if_running();
    }
}

// Main thread.
void AxisMocapReceiver::set_relay_channel(int p_channel) {
    relay_channel = std::clamp(p_channel, 0, 255);
}

// Main thread, from start(): the relay's part of the configuration, and its signals.
void AxisMocapReceiver::apply_relay_config(axis::ReceiverConfig& r_config) {
    r_config.rotation_order = axis::RotationOrder(int(rotation_order));
    if (relay_to_multiplayer) {
        const float rate = simulate ? float(simulator_rate) : 0.0f;
        relay_outbox->configure(source_skeleton().kind, source_skeleton().order, rate);
        r_config.relay_out = relay_outbox;
        relay_roster.clear();
        relay_sent = 0; // session totals, like the core's
        relay_send_ns = 0;
    }
}

// Main thread: connects or disconnects this receiver to its tree's SceneMultiplayer.
void AxisMocapReceiver::connect_relay_signals(bool p_connect) {
    SceneMultiplayer* mp = scene_multiplayer(*this);
    if (p_connect && mp == nullptr && (relay_to_multiplayer || uses_multiplayer_transport())) {
        emit_signal(AXIS_NAME(error_occurred),
                    String("AxisMocapReceiver: the relay needs the node in a tree whose multiplayer is a "
                           "SceneMultiplayer."));
        return;
    }
    if (mp == nullptr) {
        relay_multiplayer_id = 0;
        return;
    }
    const Callable on_packet = callable_mp(this, &AxisMocapReceiver::on_relay_packet);
    const Callable on_peer = callable_mp(this, &AxisMocapReceiver::on_relay_peer_connected);
    if (p_connect) {
        relay_multiplayer_id = mp->get_instance_id();
        if (uses_multiplayer_transport() && !mp->is_connected("peer_packet", on_packet)) {
            mp->connect("peer_packet", on_packet);
        }
        if (relay_to_multiplayer && !mp->is_connected("peer_connected", on_peer)) {
            mp->connect("peer_connected", on_peer);
        }
    } else {
        if (mp->is_connected("peer_packet", on_packet)) {
            mp->disconnect("peer_packet", on_packet);
        }
        if (mp->is_connected("peer_connected", on_peer)) {
            mp->disconnect("peer_connected", on_peer);
        }
        relay_multiplayer_id = 0;
    }
}

// Main thread (SceneMultiplayer.peer_packet, during the tree's multiplayer poll).
void AxisMocapReceiver::on_relay_packet(int64_t p_sender, const PackedByteArray& p_packet) {
    receiver->push_relay_packet(p_sender, p_packet.ptr(), size_t(p_packet.size()));
    // The stage's skeleton is the fact: a viewer follows its roster, no setting to match by hand.
    const int kind = receiver->relay_skeleton_kind();
    if (kind >= 0 && kind != int(skeleton_kind)) {
        set_skeleton_kind(kind == int(axis::SkeletonKind::AxisNeuron) ? SKELETON_AXIS_NEURON
                                                                      : SKELETON_AXIS_STUDIO);
        // That restarted the session, whose receiver has no roster yet: the packet that carried
        // it is the new session's first (the stage sends a roster only on change and to joiners).
        receiver->push_relay_packet(p_sender, p_packet.ptr(), size_t(p_packet.size()));
    }
}

// Main thread (SceneMultiplayer.peer_connected): a late joiner gets the roster before its first pose.
void AxisMocapReceiver::on_relay_peer_connected(int64_t p_peer) {
    SceneMultiplayer* mp = scene_multiplayer(*this);
    if (mp != nullptr && serving(*mp) && !relay_roster.is_empty()) {
        mp->send_bytes(relay_roster, int32_t(p_peer), MultiplayerPeer::TRANSFER_MODE_RELIABLE, relay_channel);
    }
}

// Main thread, every process: the roster when it changed, then every queued pose packet. Without a
// server peer the packets are drained and dropped, so the stage's ring never fills.
void AxisMocapReceiver::publish_relay() {
    if (!relay_to_multiplayer) {
        return;
    }
    const int64_t started = axis::monotonic_ns();
    SceneMultiplayer* mp = scene_multiplayer(*this);
    const bool send = mp != nullptr && serving(*mp);
    if (relay_outbox->take_roster(relay_roster_bytes)) {
        relay_roster.resize(int64_t(relay_roster_bytes.size()));
        std::memcpy(relay_roster.ptrw(), relay_roster_bytes.data(), relay_roster_bytes.size());
        if (send) {
            mp->send_bytes(relay_roster, 0, MultiplayerPeer::TRANSFER_MODE_RELIABLE, relay_channel);
        }
    }
    // Every pending packet (all performers, all stream frames since the last process), as few
    // datagrams as they fit: ENet's per-command header is paid per datagram, not per performer.
    while (relay_outbox->pop_datagram(relay_datagram)) {
        if (!send) {
            continue;
        }
        PackedByteArray& bytes =
            relay_datagram_bytes[std::min<size_t>(relay_datagram.count, relay_datagram_bytes.size() - 1)];
        if (bytes.size() != int64_t(relay_datagram.size)) {
            bytes.resize(int64_t(relay_datagram.size));
        }
        std::memcpy(bytes.ptrw(), relay_datagram.bytes.data(), relay_datagram.size);
        mp->send_bytes(bytes, 0, MultiplayerPeer::TRANSFER_MODE_UNRELIABLE_ORDERED, relay_channel);
        relay_sent += relay_datagram.count; // pose packets, one per performer per frame
    }
    relay_send_ns += axis::monotonic_ns() - started;
}

// Main thread: the relay's counters for get_stats().
void AxisMocapReceiver::relay_stats(Dictionary& r_stats) const {
    const axis::relay::InboxStats in = receiver->relay_stats();
    r_stats["relay_packets"] = int64_t(in.packets);
    r_stats["relay_poses"] = int64_t(in.poses);
    r_stats["relay_rosters"] = int64_t(in.rosters);
    r_stats["relay_rejected_sender"] = int64_t(in.rejected_sender);
    r_stats["relay_malformed"] = int64_t(in.malformed);
    r_stats["relay_awaiting_roster"] = int64_t(in.awaiting_roster);
    r_stats["relay_overflows"] = int64_t(in.overflows);
    const axis::relay::OutboxStats out = relay_outbox->stats();
    r_stats["relay_sent"] = int64_t(relay_sent);
    r_stats["relay_send_ms"] = double(relay_send_ns) / 1e6; // main thread, in publish_relay()
    r_stats["relay_queued"] = int64_t(out.packets);
    r_stats["relay_send_overflows"] = int64_t(out.overflows);
    r_stats["relay_unrelayable"] = int64_t(out.unrelayable);
    r_stats["relay_roster_revisions"] = int64_t(out.rosters);
}

void AxisMocapReceiver::bind_relay_methods() {
    ADD_GROUP("Multiplayer Relay", "");
    AXIS_BIND_PROPERTY(BOOL, relay_to_multiplayer, "enabled");
    AXIS_BIND_PROPERTY_RANGE(INT, relay_channel, "channel", "0,255");
    ADD_GROUP("", "");
}
