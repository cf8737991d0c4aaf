// RelayInbox: the viewer side of the relay. The main thread hands it every packet that
// SceneMultiplayer.peer_packet delivers; it keeps only the multiplayer authority's, decodes
// rosters there (rare, bounded) and queues pose packets for the receive thread, which rebuilds
// each into the BvhFrame the socket path produces. Every packet it drops is counted; memory and
// work per packet are bounded whatever a peer sends.
#pragma once

#include "core/base/frame_mailbox.h"
#include "core/base/spsc_ring.h"
#include "relay_outbox.h"
#include "relay_roster.h"

#include <atomic>
#include <cstdint>
#include <memory>

namespace axis::relay {

struct InboxStats {
    uint64_t packets = 0;         // handed to push() (a datagram of pose packets counts once)
    uint64_t poses = 0;           // pose packets turned into frames
    uint64_t rosters = 0;         // rosters accepted
    uint64_t rejected_sender = 0; // from a peer other than the authority
    uint64_t malformed = 0;       // not a relay packet, wrong size, bad slot data, bad roster
    uint64_t awaiting_roster = 0; // pose packets of a slot the roster does not list (yet)
    uint64_t overflows = 0;       // pose packets dropped because the receive thread fell behind
};

class RelayInbox {
  public:
    static constexpr size_t kDefaultCapacity = 1024;

    RelayInbox();
    ~RelayInbox();

    // Owner thread, while neither side runs: the peer whose packets count (1: the server).
    void reset(int64_t authority, size_t capacity = kDefaultCapacity);

    // Main thread: one packet from peer `sender`: a roster, or a datagram of pose packets back to
    // back, each queued on its own. True when a pose packet was queued (the receive thread should
    // wake up). Never blocks; never allocates.
    bool push(int64_t sender, const uint8_t* data, size_t size);
    // Main thread: the skeleton of the newest accepted roster (the stage's), or -1 before one.
    int roster_skeleton_kind() const { return roster_kind_; }

    // Receive thread: the next queued pose packet rebuilt into `out`, Euler angles in `order`.
    // Packets that fail are counted and skipped; false when none is left.
    bool next(RotationOrder order, BvhFrame& out);
    // Receive thread: whether a roster has arrived.
    bool has_roster() const { return roster_ != nullptr; }

    InboxStats stats() const;

  private:
    int64_t authority_ = 1;
    int roster_kind_ = -1; // main thread
    SpscRing<PosePacket> ring_;
    std::unique_ptr<FrameMailbox<Roster>> box_; // main thread writes, receive thread reads
    const Roster* roster_ = nullptr;            // receive thread
    std::unique_ptr<PosePacket> scratch_;       // main thread
    std::unique_ptr<PosePacket> pending_;       // receive thread
    std::atomic<uint64_t> packets_{0}, poses_{0}, rosters_{0}, rejected_{0}, malformed_{0}, awaiting_{0},
        overflows_{0};
};

} // namespace axis::relay
