// The lossless recording queue: raw frame bytes plus their FrameInfo, in arrival order, in one
// byte ring allocated at start. Single producer (network thread), single consumer. When a frame
// does not fit, the ring grows (on the producer's thread, up to kMaxBytes) as long as its oldest
// frame is within the record window (core/net/record_window.h) of the new one, so a consumer
// that stalls for less than that loses nothing whatever the stream's rate; past it push() refuses
// the frame and the caller counts an overflow: loss is never silent. Steady state never
// allocates: the ring only grows to the longest stall it has met.
#pragma once

#include "core/net/frame_info.h"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace axis {

class RecordQueue {
  public:
    // The ring never grows past this (a peer flooding a stalled reader): 5 s of 16 performers at
    // 240 Hz with displacement take about 30 MB.
    static constexpr size_t kMaxBytes = size_t(256) << 20;

    // Room for at least `frames` frames of 1.5 KB (a 354-value BVH frame) to begin with; fewer
    // Calc frames. With `grows` false that room is the bound (a writer whose bound is in frames,
    // not in seconds: AsyncCaptureWriter). Not thread-safe: call while neither side runs.
    void reset(size_t frames, bool grows = true);
    bool enabled() const { return capacity_ != 0; }

    // Producer thread.
    bool push(const FrameInfo& info, const uint8_t* data, size_t size);
    // Consumer thread. Copies the oldest frame into `bytes` (resized; reuse it to avoid allocations).
    bool pop(FrameInfo& info, std::vector<uint8_t>& bytes);
    // Any thread.
    size_t frames() const;
    // Any thread: the ring's size in bytes now.
    size_t capacity_bytes() const { return capacity_bytes_.load(std::memory_order_relaxed); }

  private:
    struct Record {
        uint32_t size; // payload bytes; kWrap marks "continue at the start of the ring"
        uint32_t reserved;
        FrameInfo info;
    };
    static constexpr uint32_t kWrap = 0xffffffffu;
    static size_t padded(size_t n) { return (n + 7) & ~size_t(7); }
    // Producer thread: a ring of at least `bytes` holding the pending frames, if the bound allows.
    bool grow(size_t bytes);
    // The receive time of the oldest pending frame (producer thread; the consumer only reads).
    int64_t oldest_receive_ns(uint64_t tail) const;

    std::unique_ptr<uint8_t[]> ring_;
    size_t capacity_ = 0; // bytes, multiple of 8
    bool grows_ = true;
    alignas(64) std::atomic<uint64_t> head_{0}; // bytes written (monotonic)
    alignas(64) std::atomic<uint64_t> tail_{0}; // bytes consumed (monotonic)
    std::atomic<uint64_t> count_in_{0}, count_out_{0};
    std::atomic<size_t> capacity_bytes_{0};
    std::mutex pop_mutex_; // pop() and grow(): the ring is replaced under it
};

} // namespace axis
