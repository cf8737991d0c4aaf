// Bounded single-producer / single-consumer queue of fixed-size values, allocated once.
// push() fails instead of waiting when full, so the producer (the network thread) never blocks;
// the caller counts the loss.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace axis {

template <class T> class SpscRing {
  public:
    explicit SpscRing(size_t capacity = 0) { reset(capacity); }

    // Not thread-safe: call while neither side runs.
    void reset(size_t capacity) {
        capacity_ = capacity;
        items_.reset(capacity ? new T[capacity] : nullptr);
        head_.store(0, std::memory_order_relaxed);
        tail_.store(0, std::memory_order_relaxed);
    }

    bool push(const T& value) {
        uint64_t head = head_.load(std::memory_order_relaxed);
        if (head - tail_.load(std::memory_order_acquire) >= capacity_) {
            return false;
        }
        items_[head % capacity_] = value;
        head_.store(head + 1, std::memory_order_release);
        return true;
    }

    bool pop(T& out) {
        uint64_t tail = tail_.load(std::memory_order_relaxed);
        if (tail == head_.load(std::memory_order_acquire)) {
            return false;
        }
        out = items_[tail % capacity_];
        tail_.store(tail + 1, std::memory_order_release);
        return true;
    }

    size_t size() const {
        return size_t(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
    }
    size_t capacity() const { return capacity_; }

  private:
    std::unique_ptr<T[]> items_;
    size_t capacity_ = 0;
    alignas(64) std::atomic<uint64_t> head_{0};
    alignas(64) std::atomic<uint64_t> tail_{0};
};

} // namespace axis
