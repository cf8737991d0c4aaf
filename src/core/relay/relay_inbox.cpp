#include "relay_inbox.h"

#include "pose_packet.h"

#include <algorithm>
#include <cstring>

namespace axis::relay {

namespace {
void bump(std::atomic<uint64_t>& counter) {
    counter.fetch_add(1, std::memory_order_relaxed);
}
} // namespace

RelayInbox::RelayInbox()
    : box_(std::make_unique<FrameMailbox<Roster>>()), scratch_(std::make_unique<PosePacket>()),
      pending_(std::make_unique<PosePacket>()) {}

RelayInbox::~RelayInbox() = default;

void RelayInbox::reset(int64_t authority, size_t capacity) {
    authority_ = authority;
    ring_.reset(capacity);
    box_ = std::make_unique<FrameMailbox<Roster>>();
    roster_ = nullptr;
    roster_kind_ = -1;
    packets_ = poses_ = rosters_ = rejected_ = malformed_ = awaiting_ = overflows_ = 0;
}

bool RelayInbox::push(int64_t sender, const uint8_t* data, size_t size) {
    bump(packets_);
    if (sender != authority_) {
        bump(rejected_);
        return false;
    }
    if (size == 0 || data == nullptr) {
        bump(malformed_);
        return false;
    }
    if (data[0] == kRosterType) {
        // Decoded in place into the mailbox's spare buffer: published only when whole and valid.
        if (decode_roster(data, size, box_->write_buffer())) {
            roster_kind_ = int(box_->write_buffer().kind);
            box_->publish();
            bump(rosters_);
        } else {
            bump(malformed_);
        }
        return false;
    }
    if (size > kMaxPoseDatagramBytes) {
        bump(malformed_); // no stage sends more: bounded work per packet
        return false;
    }
    // A pose datagram: packets back to back, each as long as its own header says. A piece that is
    // no pose packet ends the datagram (nothing after it can be framed; counted once). A short
    // last piece is queued as it is and refused on decode, like a lone packet of the wrong size.
    bool queued = false;
    for (size_t at = 0; at < size;) {
        const size_t left = size - at;
        const size_t claimed = pose_packet_claimed_size(data + at, left);
        if (claimed == 0 || left < kPoseHeaderBytes) {
            bump(malformed_);
            break;
        }
        const size_t piece = std::min(claimed, left);
        scratch_->size = uint16_t(piece);
        std::memcpy(scratch_->bytes.data(), data + at, piece);
        if (ring_.push(*scratch_)) {
            queued = true;
        } else {
            bump(overflows_);
        }
        at += piece;
    }
    return queued;
}

bool RelayInbox::next(RotationOrder order, BvhFrame& out) {
    while (ring_.pop(*pending_)) {
        // Read per packet: a roster published before this packet was queued is seen here.
        if (const Roster* fresh = box_->read()) {
            roster_ = fresh;
        }
        const int slot = pose_packet_slot(pending_->bytes.data(), pending_->size);
        if (roster_ == nullptr || slot < 0 || slot >= roster_->count) {
            bump(awaiting_);
            continue;
        }
        if (!decode_pose_packet(pending_->bytes.data(), pending_->size, roster_->entries[size_t(slot)], order,
                                out)) {
            bump(malformed_);
            continue;
        }
        bump(poses_);
        return true;
    }
    return false;
}

InboxStats RelayInbox::stats() const {
    InboxStats s;
    s.packets = packets_.load(std::memory_order_relaxed);
    s.poses = poses_.load(std::memory_order_relaxed);
    s.rosters = rosters_.load(std::memory_order_relaxed);
    s.rejected_sender = rejected_.load(std::memory_order_relaxed);
    s.malformed = malformed_.load(std::memory_order_relaxed);
    s.awaiting_roster = awaiting_.load(std::memory_order_relaxed);
    s.overflows = overflows_.load(std::memory_order_relaxed);
    return s;
}

} // namespace axis::relay
