#include "record_queue.h"

#include "record_window.h"

#include <algorithm>
#include <cstring>

namespace axis {

void RecordQueue::reset(size_t frames, bool grows) {
    grows_ = grows;
    capacity_ = frames ? padded(frames * (sizeof(Record) + 1504) + 65536) : 0;
    ring_.reset(capacity_ ? new uint8_t[capacity_] : nullptr);
    head_.store(0);
    tail_.store(0);
    count_in_.store(0);
    count_out_.store(0);
    capacity_bytes_.store(capacity_);
}

int64_t RecordQueue::oldest_receive_ns(uint64_t tail) const {
    size_t pos = size_t(tail % capacity_);
    const size_t to_end = capacity_ - pos;
    uint32_t mark = 0;
    if (to_end < sizeof(Record)) {
        pos = 0;
    } else {
        std::memcpy(&mark, ring_.get() + pos, sizeof mark);
        if (mark == kWrap) {
            pos = 0;
        }
    }
    Record rec;
    std::memcpy(&rec, ring_.get() + pos, sizeof rec);
    return rec.info.receive_ns;
}

bool RecordQueue::grow(size_t bytes) {
    if (capacity_ >= kMaxBytes) {
        return false;
    }
    const size_t capacity = padded(std::min(kMaxBytes, std::max(bytes, capacity_ * 2)));
    std::unique_ptr<uint8_t[]> ring(new uint8_t[capacity]);
    // The consumer waits here for at most one copy of the pending frames, once per doubling.
    std::lock_guard<std::mutex> lock(pop_mutex_);
    uint64_t tail = tail_.load(std::memory_order_acquire);
    const uint64_t head = head_.load(std::memory_order_relaxed);
    size_t out = 0;
    while (tail != head) {
        size_t pos = size_t(tail % capacity_);
        const size_t to_end = capacity_ - pos;
        uint32_t mark = 0;
        if (to_end >= sizeof(Record)) {
            std::memcpy(&mark, ring_.get() + pos, sizeof mark);
        }
        if (to_end < sizeof(Record) || mark == kWrap) {
            tail += to_end;
            continue;
        }
        Record rec;
        std::memcpy(&rec, ring_.get() + pos, sizeof rec);
        const size_t need = sizeof(Record) + padded(rec.size);
        std::memcpy(ring.get() + out, ring_.get() + pos, need);
        out += need;
        tail += need;
    }
    ring_ = std::move(ring);
    capacity_ = capacity;
    tail_.store(0, std::memory_order_relaxed);
    head_.store(out, std::memory_order_release);
    capacity_bytes_.store(capacity_, std::memory_order_relaxed);
    return true;
}

bool RecordQueue::push(const FrameInfo& info, const uint8_t* data, size_t size) {
    if (!capacity_) {
        return false;
    }
    const size_t need = sizeof(Record) + padded(size);
    uint64_t head = head_.load(std::memory_order_relaxed);
    uint64_t tail = tail_.load(std::memory_order_acquire);
    size_t pos = size_t(head % capacity_);
    size_t to_end = capacity_ - pos;
    // A record never straddles the end: skip the remainder (marked when there is room for a mark).
    size_t skip = to_end < need ? to_end : 0;
    if (need + skip > capacity_ - size_t(head - tail)) {
        // Full. Within the record window of its oldest frame, make room instead of losing one.
        const bool keep_all = head == tail || !beyond_record_window(oldest_receive_ns(tail), info.receive_ns);
        if (!grows_ || !keep_all || !grow(size_t(head - tail) + 2 * need)) {
            return false;
        }
        return push(info, data, size);
    }
    if (skip) {
        if (skip >= sizeof(uint32_t)) {
            uint32_t mark = kWrap;
            std::memcpy(ring_.get() + pos, &mark, sizeof mark);
        }
        head += skip;
        pos = 0;
    }
    Record rec{uint32_t(size), 0, info};
    std::memcpy(ring_.get() + pos, &rec, sizeof rec);
    std::memcpy(ring_.get() + pos + sizeof rec, data, size);
    count_in_.fetch_add(1, std::memory_order_relaxed);
    head_.store(head + need, std::memory_order_release);
    return true;
}

bool RecordQueue::pop(FrameInfo& info, std::vector<uint8_t>& bytes) {
    std::lock_guard<std::mutex> lock(pop_mutex_);
    if (!capacity_) {
        return false;
    }
    uint64_t tail = tail_.load(std::memory_order_relaxed);
    uint64_t head = head_.load(std::memory_order_acquire);
    if (tail == head) {
        return false;
    }
    size_t pos = size_t(tail % capacity_);
    size_t to_end = capacity_ - pos;
    uint32_t mark = 0;
    if (to_end < sizeof(Record)) {
        tail += to_end;
        pos = 0;
    } else {
        std::memcpy(&mark, ring_.get() + pos, sizeof mark);
        if (mark == kWrap) {
            tail += to_end;
            pos = 0;
        }
    }
    Record rec;
    std::memcpy(&rec, ring_.get() + pos, sizeof rec);
    info = rec.info;
    bytes.resize(rec.size);
    std::memcpy(bytes.data(), ring_.get() + pos + sizeof rec, rec.size);
    count_out_.fetch_add(1, std::memory_order_relaxed);
    tail_.store(tail + sizeof(Record) + padded(rec.size), std::memory_order_release);
    return true;
}

size_t RecordQueue::frames() const {
    return size_t(count_in_.load(std::memory_order_acquire) - count_out_.load(std::memory_order_acquire));
}

} // namespace axis
