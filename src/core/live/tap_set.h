// TapSet<Frame>: the taps of a lossless path, each a bounded ring of the frames of one avatar,
// read by one consumer at its own pace. A full ring never refuses a frame: it overwrites its
// oldest and counts it, so a slow reader sees a counted gap, never a silent one. A tap opened
// with `grow` instead doubles its ring while the frames in it span less than the record window
// (core/net/record_window.h; receive_time_ns(frame) gives a frame's time), so its bound is in
// seconds of the stream, not in frames. Tap ids are small integers, reused after close(). Used by
// PerformerFeed (decoded BVH frames, growing taps) and CalcTaps.
//
// Not thread-safe. open() allocates the ring; otherwise only a growing ring allocates, up to the
// longest stall it has met.
#pragma once

#include "core/net/record_window.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace axis {

template <class Frame> class TapSet {
  public:
    // A growing ring stops at this many frames (5 s at 2 kHz) whatever the stream claims.
    static constexpr size_t kMaxGrownFrames = 10000;

    int open(uint32_t avatar, size_t capacity, bool grow = false) {
        auto tap = std::make_unique<Tap>();
        tap->avatar = avatar;
        tap->grow = grow;
        tap->ring.resize(std::max<size_t>(1, capacity));
        auto free = std::find(taps_.begin(), taps_.end(), nullptr);
        if (free != taps_.end()) {
            *free = std::move(tap);
            return int(free - taps_.begin());
        }
        taps_.push_back(std::move(tap));
        return int(taps_.size() - 1);
    }

    void close(int tap) {
        if (is_open(tap)) {
            taps_[size_t(tap)].reset();
        }
    }

    bool is_open(int tap) const { return find(tap) != nullptr; }

    // How many taps are open.
    size_t open_count() const {
        return size_t(std::count_if(taps_.begin(), taps_.end(), [](const auto& t) { return t != nullptr; }));
    }

    // The avatar of an open tap, or -1.
    int64_t avatar(int tap) const {
        const Tap* t = find(tap);
        return t ? int64_t(t->avatar) : -1;
    }

    // Whether any open tap is on this avatar.
    bool wants(uint32_t avatar) const {
        return std::any_of(taps_.begin(), taps_.end(),
                           [avatar](const auto& t) { return t && t->avatar == avatar; });
    }

    // Calls fill(Frame& slot) once per open tap of `avatar`, with the slot its next frame goes to.
    template <class Fill> void push(uint32_t avatar, Fill&& fill) {
        for (auto& tap : taps_) {
            if (!tap || tap->avatar != avatar) {
                continue;
            }
            if (tap->head - tap->tail >= tap->ring.size() && !(tap->grow && grow(*tap))) {
                ++tap->tail; // the oldest is overwritten: the reader sees a gap
                ++tap->overflows;
            }
            fill(tap->ring[size_t(tap->head % tap->ring.size())]);
            ++tap->head;
        }
    }

    // The oldest frame of the tap not yet returned, or nullptr. Valid until the next push().
    const Frame* next(int tap) {
        Tap* t = const_cast<Tap*>(find(tap));
        if (t == nullptr || t->tail == t->head) {
            return nullptr;
        }
        return &t->ring[size_t(t->tail++ % t->ring.size())];
    }

    size_t pending(int tap) const {
        const Tap* t = find(tap);
        return t ? size_t(t->head - t->tail) : 0;
    }

    // Frames the tap lost because nobody called next() before its ring filled.
    uint64_t overflows(int tap) const {
        const Tap* t = find(tap);
        return t ? t->overflows : 0;
    }

    // Forgets every pending frame; taps stay open, overflows stay counted.
    void clear() {
        for (auto& tap : taps_) {
            if (tap) {
                tap->tail = tap->head;
            }
        }
    }

  private:
    struct Tap {
        uint32_t avatar = 0;
        bool grow = false;
        std::vector<Frame> ring;
        uint64_t head = 0; // frames written (monotonic)
        uint64_t tail = 0; // frames returned by next()
        uint64_t overflows = 0;
    };

    // A full ring whose frames span less than the record window doubles (in order, oldest first).
    template <class T> static bool grow(T& tap) {
        const size_t capacity = tap.ring.size();
        const Frame& oldest = tap.ring[size_t(tap.tail % capacity)];
        const Frame& newest = tap.ring[size_t((tap.head - 1) % capacity)];
        if (capacity >= kMaxGrownFrames ||
            beyond_record_window(receive_time_ns(oldest), receive_time_ns(newest))) {
            return false;
        }
        std::vector<Frame> ring(std::min(capacity * 2, kMaxGrownFrames));
        for (uint64_t k = tap.tail; k != tap.head; ++k) {
            ring[size_t(k - tap.tail)] = std::move(tap.ring[size_t(k % capacity)]);
        }
        tap.head -= tap.tail;
        tap.tail = 0;
        tap.ring.swap(ring);
        return true;
    }

    const Tap* find(int tap) const {
        return tap >= 0 && size_t(tap) < taps_.size() ? taps_[size_t(tap)].get() : nullptr;
    }

    std::vector<std::unique_ptr<Tap>> taps_; // index = tap id; nullptr when closed
};

} // namespace axis
