// The relay viewer's session (Transport::Relay): a stage's pose packets, which the main thread
// hands to the receiver's inbox (Receiver::push_relay_packet), rebuilt into frames and
// re-encoded into the bytes Axis Studio would send, so that the framer, decoder, mailboxes,
// stats, record queue, the frame observer and a relay outbox see exactly what a socket would
// have given them. Connected once the first pose arrives; no remote control (a stage does not
// pass commands on, so they report "no reply").
#pragma once

#include "core/net/byte_source.h"
#include "core/protocol/bvh_frame.h"
#include "core/protocol/rotation_order.h"
#include "core/relay/relay_inbox.h"

#include <memory>
#include <vector>

namespace axis {

class RelaySource final : public ByteSource {
  public:
    // `inbox` outlives the source (the receiver owns it: the main thread pushes into it and reads
    // its stats whether or not a session runs). Frames carry their Euler angles in `order`.
    RelaySource(relay::RelayInbox& inbox, RotationOrder order) : inbox_(inbox), order_(order) {}

    bool open(std::string* error) override;
    bool connected() const override { return false; } // until the first pose
    void begin(ByteSink&, int64_t) override {}
    bool wait(const Socket& wake, int64_t now_ns) override;
    void read(ByteSink& sink, const std::atomic<bool>& stop) override;
    void send(RemoteChannel&, int64_t) override {}
    void end(ByteSink& sink, int64_t now_ns) override;
    void close() override {}

  private:
    relay::RelayInbox& inbox_;
    RotationOrder order_;
    bool had_roster_ = false;
    std::unique_ptr<BvhFrame> frame_; // the frame rebuilt from a pose packet
    std::vector<uint8_t> bytes_;      // ...and its wire bytes
};

} // namespace axis
