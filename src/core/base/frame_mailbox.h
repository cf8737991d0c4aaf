// Latest-value mailbox (triple buffer): one writer thread publishes, readers take the newest
// complete value. Neither side ever waits for the other and a reader never sees a half-written
// value. Readers must be serialised among themselves (the receiver holds a reader-side mutex
// that the writer never touches).
#pragma once

#include <atomic>
#include <cstdint>

namespace axis {

template <class T> class FrameMailbox {
  public:
    // Writer: fill this in place, then publish(). The buffer is the writer's until then.
    T& write_buffer() { return slots_[back_]; }
    void publish() {
        uint8_t old = middle_.exchange(uint8_t(back_ | kFresh), std::memory_order_acq_rel);
        back_ = old & kIndexMask;
    }

    // Reader: the newest published value, or nullptr before the first publish(). The pointer
    // stays valid and unchanged until this reader's next read().
    const T* read() {
        if (middle_.load(std::memory_order_acquire) & kFresh) {
            uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
            front_ = old & kIndexMask;
            has_value_ = true;
        }
        return has_value_ ? &slots_[front_] : nullptr;
    }

  private:
    static constexpr uint8_t kFresh = 4;
    static constexpr uint8_t kIndexMask = 3;

    T slots_[3]{};
    std::atomic<uint8_t> middle_{1};
    uint8_t back_ = 0;       // writer only
    uint8_t front_ = 2;      // reader only
    bool has_value_ = false; // reader only
};

} // namespace axis
