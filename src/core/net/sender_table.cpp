#include "sender_table.h"

namespace axis {

SenderTable::SenderTable(size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {
    entries_.reserve(capacity_);
}

size_t SenderTable::slot_for(uint32_t ipv4, uint16_t port) {
    ++uses_;
    Entry* oldest = nullptr;
    Entry* free_entry = nullptr;
    for (Entry& e : entries_) {
        if (!e.used) {
            free_entry = free_entry ? free_entry : &e;
            continue;
        }
        if (e.ipv4 == ipv4 && e.port == port) {
            e.last_use = uses_;
            return size_t(&e - entries_.data());
        }
        if (!oldest || e.last_use < oldest->last_use) {
            oldest = &e;
        }
    }
    Entry* e = free_entry;
    if (!e && entries_.size() < capacity_) {
        entries_.push_back(Entry{});
        e = &entries_.back();
        e->framer = std::make_unique<Framer>();
        e->framer->set_remote_sink(remote_sink_, remote_context_);
    }
    if (!e) {
        e = oldest;
        ++evictions_;
        evicted_bytes_ += e->framer->buffered();
        e->framer->reset();
    }
    e->ipv4 = ipv4;
    e->port = port;
    e->last_use = uses_;
    e->used = true;
    return size_t(e - entries_.data());
}

void SenderTable::set_remote_sink(Framer::RemoteSink p_sink, void* p_context) {
    remote_sink_ = p_sink;
    remote_context_ = p_context;
    for (Entry& e : entries_) {
        e.framer->set_remote_sink(p_sink, p_context);
    }
}

void SenderTable::clear() {
    // The framers stay allocated (and keep their stats) for the senders to come.
    for (Entry& e : entries_) {
        e.framer->reset();
        e.used = false;
    }
}

size_t SenderTable::senders() const {
    size_t n = 0;
    for (const Entry& e : entries_) {
        n += e.used ? 1 : 0;
    }
    return n;
}

FramerStats SenderTable::stats() const {
    FramerStats t;
    for (const Entry& e : entries_) {
        const FramerStats& s = e.framer->stats();
        t.frames += s.frames;
        t.bytes += s.bytes;
        t.resyncs += s.resyncs;
        t.bytes_skipped += s.bytes_skipped;
        t.command_packets += s.command_packets;
    }
    t.bytes_skipped += evicted_bytes_;
    return t;
}

size_t SenderTable::buffered() const {
    size_t n = 0;
    for (const Entry& e : entries_) {
        n += e.used ? e.framer->buffered() : 0;
    }
    return n;
}

} // namespace axis
