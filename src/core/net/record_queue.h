// The lossless recording queue: raw frame bytes plus their FrameInfo, in arrival order, in one
// byte ring allocated at start. Single producer (network thread), single consumer. When a frame
// does not fit, push() refuses it and the caller counts an overflow: loss is never silent.
#pragma once

#include "core/net/frame_info.h"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace axis {

class RecordQueue {
  public:
    // Room for at least `frames` frames of 1.5 KB (a 354-value BVH frame); fewer Calc frames.
    void reset(size_t frames);
    bool enabled() const { return capacity_ != 0; }

    bool push(const FrameInfo& info, const uint8_t* data, size_t size);
    // Copies the oldest frame into `bytes` (resized; reuse it to avoid allocations).
    bool pop(FrameInfo& info, std::vector<uint8_t>& bytes);
    size_t frames() const;

  private:
    struct Record {
        uint32_t size; // payload bytes; kWrap marks "continue at the start of the ring"
        uint32_t reserved;
        FrameInfo info;
    };
    static constexpr uint32_t kWrap = 0xffffffffu;
    static size_t padded(size_t n) { return (n + 7) & ~size_t(7); }

    std::unique_ptr<uint8_t[]> ring_;
    size_t capacity_ = 0;                       // bytes, multiple of 8
    alignas(64) std::atomic<uint64_t> head_{0}; // bytes written (monotonic)
    alignas(64) std::atomic<uint64_t> tail_{0}; // bytes consumed (monotonic)
    std::atomic<uint64_t> count_in_{0}, count_out_{0};
};

} // namespace axis
