// RelayOutbox: the stage side of the relay. The receive thread hands it every BVH frame it
// decodes (FramePipeline); it keeps the roster and turns each frame into a pose packet in a
// bounded ring that the main thread drains into SceneMultiplayer.send_bytes, as many packets to a
// datagram as fit (docs/protocol.md §8.1). Neither side waits: a full ring drops the packet and
// counts it.
#pragma once

#include "core/base/frame_mailbox.h"
#include "core/base/spsc_ring.h"
#include "relay_roster.h"

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

namespace axis::relay {

struct PosePacket {
    uint16_t size = 0;
    std::array<uint8_t, kMaxPosePacketBytes> bytes{};
};

// Pose packets back to back, at most kMaxPoseDatagramBytes: what one send_bytes call carries.
struct PoseDatagram {
    uint16_t size = 0;
    uint16_t count = 0; // pose packets in it
    std::array<uint8_t, kMaxPoseDatagramBytes> bytes{};
};

struct OutboxStats {
    uint64_t packets = 0;     // pose packets queued
    uint64_t unrelayable = 0; // frames of another layout, or beyond kMaxAvatars performers
    uint64_t overflows = 0;   // pose packets dropped because the main thread did not drain
    uint64_t clamped = 0;     // positions beyond the packet's range
    uint64_t rosters = 0;     // roster revisions
};

class RelayOutbox {
  public:
    static constexpr size_t kDefaultCapacity = 2048; // 32 performers for half a second at 120 Hz

    RelayOutbox();
    ~RelayOutbox();

    // Owner thread, while no writer runs: the skeleton and channel order of the stage's frames, its
    // rate (0: unknown). Forgets the roster and every queued packet.
    void configure(SkeletonKind kind, RotationOrder order, float rate_hz, size_t capacity = kDefaultCapacity);

    // Writer (receive thread): one decoded BVH frame. Never allocates.
    void publish(const BvhFrame& frame);

    // Main thread: the roster when it changed since the last call (encoded into `out`).
    bool take_roster(std::vector<uint8_t>& out);
    // Main thread: the oldest pose packet not yet sent.
    bool pop(PosePacket& out);
    // Main thread: the oldest pose packets not yet sent, as many as fit one datagram, in order;
    // false when none is queued. Work bounded by the datagram's size.
    bool pop_datagram(PoseDatagram& out);
    // Any thread.
    OutboxStats stats() const;

  private:
    struct Update {
        Roster roster;
        uint64_t revision = 0;
    };
    // Writer side.
    Roster roster_;
    uint64_t revision_ = 0;
    RotationOrder order_ = kDefaultRotationOrder;
    std::unique_ptr<PosePacket> scratch_;
    // Shared.
    std::unique_ptr<FrameMailbox<Update>> box_;
    SpscRing<PosePacket> ring_;
    std::atomic<uint64_t> packets_{0}, unrelayable_{0}, overflows_{0}, clamped_{0}, rosters_{0};
    // Main thread.
    uint64_t taken_revision_ = 0;
    std::unique_ptr<PosePacket> held_; // popped, did not fit the last datagram: first in the next
    bool holding_ = false;
};

} // namespace axis::relay
