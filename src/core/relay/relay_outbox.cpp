#include "relay_outbox.h"

#include "pose_packet.h"

namespace axis::relay {

RelayOutbox::RelayOutbox()
    : roster_(), scratch_(std::make_unique<PosePacket>()), box_(std::make_unique<FrameMailbox<Update>>()),
      held_(std::make_unique<PosePacket>()) {}

RelayOutbox::~RelayOutbox() = default;

void RelayOutbox::configure(SkeletonKind kind, RotationOrder order, float rate_hz, size_t capacity) {
    roster_.kind = kind;
    roster_.order = order;
    roster_.rate_hz = rate_hz;
    roster_.count = 0;
    order_ = order;
    // A fresh mailbox: the main thread starts from revision 0 again, and so does the writer.
    box_ = std::make_unique<FrameMailbox<Update>>();
    revision_ = 0;
    taken_revision_ = 0;
    holding_ = false;
    ring_.reset(capacity);
    packets_ = unrelayable_ = overflows_ = clamped_ = rosters_ = 0;
}

void RelayOutbox::publish(const BvhFrame& frame) {
    if (!relayable(frame)) {
        unrelayable_.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    int slot = roster_.find(frame.avatar_index);
    bool changed = false;
    if (slot < 0) {
        if (roster_.count >= kMaxAvatars) {
            unrelayable_.fetch_add(1, std::memory_order_relaxed);
            return;
        }
        slot = roster_.count++;
        changed = true;
    } else {
        changed = !entry_matches(roster_.entries[size_t(slot)], frame);
    }
    if (changed) {
        entry_from_frame(frame, roster_.entries[size_t(slot)]);
        Update& u = box_->write_buffer();
        u.roster = roster_;
        u.revision = ++revision_;
        box_->publish();
        rosters_.fetch_add(1, std::memory_order_relaxed);
    }
    bool clamped = false;
    scratch_->size =
        uint16_t(encode_pose_packet(frame, uint8_t(slot), order_, scratch_->bytes.data(), &clamped));
    if (clamped) {
        clamped_.fetch_add(1, std::memory_order_relaxed);
    }
    if (ring_.push(*scratch_)) {
        packets_.fetch_add(1, std::memory_order_relaxed);
    } else {
        overflows_.fetch_add(1, std::memory_order_relaxed);
    }
}

bool RelayOutbox::take_roster(std::vector<uint8_t>& out) {
    const Update* u = box_->read();
    if (u == nullptr || u->revision == taken_revision_) {
        return false;
    }
    taken_revision_ = u->revision;
    encode_roster(u->roster, out);
    return true;
}

bool RelayOutbox::pop(PosePacket& out) {
    if (holding_) {
        out = *held_;
        holding_ = false;
        return true;
    }
    return ring_.pop(out);
}

bool RelayOutbox::pop_datagram(PoseDatagram& out) {
    out.size = 0;
    out.count = 0;
    while (holding_ || ring_.pop(*held_)) {
        holding_ = true;
        if (out.size + held_->size > out.bytes.size()) {
            break; // kept for the next datagram
        }
        std::memcpy(out.bytes.data() + out.size, held_->bytes.data(), held_->size);
        out.size = uint16_t(out.size + held_->size);
        ++out.count;
        holding_ = false;
    }
    return out.count > 0;
}

OutboxStats RelayOutbox::stats() const {
    OutboxStats s;
    s.packets = packets_.load(std::memory_order_relaxed);
    s.unrelayable = unrelayable_.load(std::memory_order_relaxed);
    s.overflows = overflows_.load(std::memory_order_relaxed);
    s.clamped = clamped_.load(std::memory_order_relaxed);
    s.rosters = rosters_.load(std::memory_order_relaxed);
    return s;
}

} // namespace axis::relay
