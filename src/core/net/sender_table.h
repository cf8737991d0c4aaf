// Per-sender reassembly state: one Framer per UDP sender (ipv4, port), so that a frame split over
// datagrams is put together only from its own sender's datagrams. Bounded whatever the peers do:
// at most `capacity` senders (each costs bytes_per_sender()), and a new sender beyond that takes
// the framer of the least recently active one, whose partial frame is dropped and counted.
// Recency is the order of feeds, not a clock, so the receiver and a reader replaying its capture
// (the same chunks in the same order) frame every datagram identically.
#pragma once

#include "core/protocol/framer.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace axis {

class SenderTable {
  public:
    static constexpr size_t kDefaultCapacity = 64;

    explicit SenderTable(size_t capacity = kDefaultCapacity);

    // The framer of that sender. Framers are allocated on first need, up to the capacity; after
    // that this never allocates.
    Framer& framer_for(uint32_t ipv4, uint16_t port) { return framer(slot_for(ipv4, port)); }
    // The same as an index below capacity(), for state a caller keeps per sender beside the
    // framer (a slot changes hands only when its sender is evicted or after clear()).
    size_t slot_for(uint32_t ipv4, uint16_t port);
    Framer& framer(size_t slot) { return *entries_[slot].framer; }
    // Every sender forgotten and every framer reset (a connection boundary). Stats are kept.
    void clear();
    // Remote-control messages (0xD4DF) seen by any sender's framer go to this sink.
    void set_remote_sink(Framer::RemoteSink p_sink, void* p_context);

    size_t capacity() const { return capacity_; }
    size_t senders() const;
    uint64_t evictions() const { return evictions_; }
    // Bytes of incomplete frames dropped by evictions.
    uint64_t evicted_bytes() const { return evicted_bytes_; }
    // Heap held now, at most capacity() * bytes_per_sender().
    size_t memory_bytes() const { return entries_.size() * bytes_per_sender(); }
    static constexpr size_t bytes_per_sender() { return sizeof(Framer) + Framer::kMaxBuffer; }
    // Summed over every framer; evicted partial frames count as skipped bytes.
    FramerStats stats() const;
    size_t buffered() const;

  private:
    struct Entry {
        uint32_t ipv4 = 0;
        uint16_t port = 0;
        uint64_t last_use = 0;
        bool used = false;
        std::unique_ptr<Framer> framer;
    };
    size_t capacity_;
    uint64_t uses_ = 0;
    uint64_t evictions_ = 0;
    uint64_t evicted_bytes_ = 0;
    std::vector<Entry> entries_; // reserved to capacity_ at construction
    Framer::RemoteSink remote_sink_ = nullptr;
    void* remote_context_ = nullptr;
};

} // namespace axis
