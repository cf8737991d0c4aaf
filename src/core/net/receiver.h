// Receiver: one background thread that reads the session's source (net/byte_source.h: TCP, UDP,
// a stage's relay packets or an in-process simulator) into the framers, and hands decoded frames
// to the main thread without ever making either side wait.
//
//   axis::ReceiverConfig cfg;               // Tcp 127.0.0.1:7001 by default
//   axis::Receiver rx;
//   if (!rx.start(cfg, &error)) ...         // UDP binds here, so the error is immediate
//   // every frame of the game loop, on the main thread:
//   axis::ReceiverEvent ev;
//   while (rx.poll_event(ev)) ...           // Connected, Disconnected, AvatarAdded, AvatarLost, Error
//   axis::BvhFrame f; axis::FrameInfo info;
//   if (rx.latest_bvh(0, f, &info)) ...     // newest complete BVH frame of avatar 0, never torn
//   rx.stop();                              // joins within 100 ms, even mid-connect
//
// Threading: start/stop/destructor from one owner thread. latest_*, avatars(), stats(),
// poll_event() and pop_recorded() may be called from any thread; they never block on the network
// thread (readers only serialise among themselves). The network thread never waits for a reader.
//
// Avatars are keyed by avatar_index (the name is carried along and can be searched with
// find_avatar). An avatar appears with its first frame and is lost after stale_timeout_ms.
//
// Mailboxes hold the newest frame of each kind per avatar: BVH (binary or string), Calc,
// legacy Calc. The record queue (enable_record_queue) keeps every frame in order until
// pop_recorded() takes it; when full, frames are dropped and counted in
// ReceiverStats::record_overflows, and an Error event says so.
#pragma once

#include "core/net/avatar_stats.h"
#include "core/net/frame_info.h"
#include "core/net/receiver_config.h"
#include "core/net/receiver_event.h"
#include "core/protocol/decoder.h"
#include "core/relay/relay_inbox.h"
#include "core/remote/request_tracker.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace axis {

class Receiver {
  public:
    Receiver();
    ~Receiver(); // stops; never hangs
    Receiver(const Receiver&) = delete;
    Receiver& operator=(const Receiver&) = delete;

    // Starts the network thread. False (with a message) if already running, the config is
    // invalid, the UDP port cannot be bound or the simulated session's source cannot be opened.
    bool start(const ReceiverConfig& config, std::string* error = nullptr);
    // Joins the network thread (within 100 ms). Mailboxes, avatars and stats stay readable.
    void stop();
    bool running() const;
    // TCP: connected now. UDP / Simulated: running (a simulator until it plays out). Relay: since
    // the stage's first pose.
    bool connected() const;
    // ReceiverConfig::capture_path could not be written (an Error event says why); the capture
    // stops there.
    bool capture_failed() const;
    // Frames written whole into ReceiverConfig::capture_path so far (any thread; final after stop()).
    uint64_t capture_frames() const;
    // UDP: the bound local port (useful with port 0). 0 otherwise.
    uint16_t bound_port() const;

    bool poll_event(ReceiverEvent& out);

    // Every avatar seen since start(), active or lost, as far as max_avatars slots hold them: when
    // all are taken, a lost or long-silent avatar's slot goes to the new one. The second form
    // reuses `out`'s storage.
    std::vector<AvatarInfo> avatars() const;
    void avatars(std::vector<AvatarInfo>& out) const;
    bool avatar(uint32_t avatar_index, AvatarInfo& out) const;
    // avatar_index of the first avatar called `name`, or -1.
    int64_t find_avatar(std::string_view name) const;

    // The newest complete frame of that kind for that avatar. False if none arrived yet.
    bool latest_bvh(uint32_t avatar_index, BvhFrame& out, FrameInfo* info = nullptr) const;
    bool latest_calc(uint32_t avatar_index, CalcFrame& out, FrameInfo* info = nullptr) const;
    bool latest_calc_legacy(uint32_t avatar_index, LegacyCalcFrame& out, FrameInfo* info = nullptr) const;

    // The oldest frame of the record queue, decoded (out.kind says which member is valid).
    bool pop_recorded(AnyFrame& out, FrameInfo* info = nullptr);
    // Same, undecoded: the frame's bytes (resized; reuse it) and info (kind, avatar_index), so a
    // consumer can skip the frames it does not want without decoding them.
    bool pop_recorded_raw(std::vector<uint8_t>& bytes, FrameInfo* info = nullptr);
    size_t recorded_pending() const;

    ReceiverStats stats() const;

    // Transport::Relay, from one thread (Godot's main thread, SceneMultiplayer.peer_packet): one
    // packet from multiplayer peer `sender`. Never blocks: a packet that cannot be queued is
    // counted and dropped. Packets of peers other than relay_authority are counted and ignored.
    void push_relay_packet(int64_t sender, const uint8_t* data, size_t size);
    // Any thread: what push_relay_packet accepted, rebuilt and dropped this session.
    relay::InboxStats relay_stats() const;
    // The thread that calls push_relay_packet: the stage's skeleton from its newest roster, or -1.
    int relay_skeleton_kind() const;

    // Remote control (protocol.md §14): queues a command for Axis Studio (any thread, never
    // blocks) and returns its request Index; its replies, timeouts and Notify messages come
    // out of poll_command_event(). Works while running; otherwise a SendFailed event follows.
    uint32_t send_command(const RemoteRequest& request);
    bool poll_command_event(RemoteEvent& out);
    RemoteStats command_stats() const;

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
};

} // namespace axis
