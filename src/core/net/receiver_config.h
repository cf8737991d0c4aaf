// How a Receiver gets its bytes. Plain data; copy it into Receiver::start().
#pragma once

#include "core/net/byte_source.h"
#include "core/protocol/avatar_limit.h"
#include "core/protocol/rotation_order.h"

#include <cstdint>
#include <memory>
#include <string>

namespace axis {

class FrameObserver;
namespace relay {
class RelayOutbox;
}

// The bounds of a receiver's settings, each set here once: the core clamps to them
// (clamp_to_limits), the Godot properties clamp to them and hint them in the inspector, the CLI
// refuses values beyond them, and the docs quote them.
//
// Avatars a receiver holds at once: kMaxAvatars (core/protocol/avatar_limit.h) is the default
// and the ceiling of max_avatars, as many as a stage relays.
//
// An avatar is lost after 50 ms to 1 h without frames (stale_timeout_ms).
constexpr int kMinStaleTimeoutMs = 50;
constexpr int kMaxStaleTimeoutMs = 3600 * 1000;
// The longest wait between two connection attempts (reconnect_max_ms): 20 ms to 10 s.
constexpr int kMinReconnectMs = 20;
constexpr int kMaxReconnectMs = 10 * 1000;
// The remote-control "no reply" time (command_timeout_ms): 50 ms (a LAN round trip with room to
// spare) to 1 h. Every reply restarts it, so a long calibration needs no long timeout.
constexpr int kMinCommandTimeoutMs = 50;
constexpr int kMaxCommandTimeoutMs = 3600 * 1000;

enum class Transport : uint8_t {
    Tcp,       // connect to Axis Studio's BVH / Calc broadcast server (host:port)
    Udp,       // bind host:port locally and take datagrams from any sender
    Simulated, // no socket: an in-process source (`source`) feeds the same framer pipeline
    Relay,     // no socket: a stage's relay packets, handed over by Receiver::push_relay_packet
};

struct ReceiverConfig {
    Transport transport = Transport::Tcp;
    // TCP: the server (an IP address connects without any lookup; a host name is resolved on
    // the network thread each attempt, which a slow DNS can delay). UDP: the local address to bind ("0.0.0.0"
    // for all interfaces); port 0 binds any free port, read it back with Receiver::bound_port().
    std::string host = "127.0.0.1";
    uint16_t port = 7001;

    int connect_timeout_ms = 1000;
    int reconnect_min_ms = kMinReconnectMs; // first retry delay after a failure; doubles per failure...
    int reconnect_max_ms = 250;             // ...up to this, so a restarted server is back well within 1 s
    int inactivity_timeout_ms = 3000;       // TCP: no byte for this long = half-open, reconnect (0: off)
    int stale_timeout_ms = 1000;            // an avatar without frames for this long is lost

    // Slots allocated at start(). A new avatar with every slot taken reuses the slot of one lost or
    // silent for 100 ms; if every avatar is streaming, its frames are counted and dropped.
    int max_avatars = kMaxAvatars;
    bool enable_record_queue = false; // lossless queue of every frame, for recorders
    // Frames the record queue has room for at start; it grows to hold kRecordWindowSeconds of the
    // stream (core/net/record_window.h) for a reader that stalls.
    int record_queue_capacity = 4096;
    int event_queue_capacity = 256;

    // When set, every chunk read from the socket is appended to this capture file
    // (io/capture_file.h) by the network thread.
    std::string capture_path;

    // Remote control (core/remote): over TCP commands go up the same connection; over UDP they
    // are datagrams to this Axis Studio address (empty host: UDP commands fail at once).
    std::string command_host;
    uint16_t command_port = 7003;
    int command_timeout_ms = 3000; // a request silent this long reports "no reply"

    // Transport::Simulated only: opens this session's source at start(), e.g. the simulator
    // (sim/simulated_source.h: simulated_source(SimulatorConfig)).
    ByteSourceFactory source;

    // Sees every BVH frame on the network thread right after its decoding (net/frame_observer.h):
    // the live layer poses it there and retargets its rigs (live/pose_hub.h). Shared: its owner
    // reads what it made while the receiver runs, and after.
    std::shared_ptr<FrameObserver> observer;

    // Relay (core/relay, docs/protocol.md §8). Transport::Relay: only packets of this peer count
    // (1: the multiplayer server), and rebuilt frames carry their Euler angles in `rotation_order`.
    int64_t relay_authority = 1;
    RotationOrder rotation_order = kDefaultRotationOrder;
    // Any transport: every BVH frame is also turned into a pose packet here, for a stage to send on.
    std::shared_ptr<relay::RelayOutbox> relay_out;
};

// Brings every setting above with a bound into it (Receiver::start does this to its copy).
void clamp_to_limits(ReceiverConfig& config);

} // namespace axis
