#include "calc_taps.h"

#include <algorithm>

namespace axis {

struct CalcTaps::Tap {
    uint32_t avatar = 0;
    std::vector<CalcTapFrame> ring; // allocated by open()
    uint64_t head = 0;              // frames written (monotonic)
    uint64_t tail = 0;              // frames returned by next()
    uint64_t overflows = 0;
};

CalcTaps::CalcTaps() = default;
CalcTaps::~CalcTaps() = default;

int CalcTaps::open(uint32_t avatar, size_t capacity) {
    auto tap = std::make_unique<Tap>();
    tap->avatar = avatar;
    tap->ring.resize(std::max<size_t>(1, capacity));
    for (size_t i = 0; i < taps_.size(); ++i) {
        if (!taps_[i]) {
            taps_[i] = std::move(tap);
            return int(i);
        }
    }
    taps_.push_back(std::move(tap));
    return int(taps_.size() - 1);
}

void CalcTaps::close(int tap) {
    if (is_open(tap)) {
        taps_[size_t(tap)].reset();
    }
}

const CalcTaps::Tap* CalcTaps::find(int tap) const {
    return tap >= 0 && size_t(tap) < taps_.size() ? taps_[size_t(tap)].get() : nullptr;
}

bool CalcTaps::is_open(int tap) const {
    return find(tap) != nullptr;
}

bool CalcTaps::wants(uint32_t avatar) const {
    return std::any_of(taps_.begin(), taps_.end(),
                       [avatar](const auto& t) { return t && t->avatar == avatar; });
}

void CalcTaps::offer(const AnyFrame& frame, const FrameInfo& info) {
    if (frame.kind != FrameKind::Calc && frame.kind != FrameKind::CalcLegacy) {
        return;
    }
    const uint32_t avatar = frame.avatar_index();
    for (auto& tap : taps_) {
        if (!tap || tap->avatar != avatar) {
            continue;
        }
        const size_t capacity = tap->ring.size();
        if (tap->head - tap->tail >= capacity) {
            ++tap->tail; // the oldest is overwritten: the reader sees a frame_index gap
            ++tap->overflows;
        }
        CalcTapFrame& slot = tap->ring[size_t(tap->head % capacity)];
        slot.info = info;
        slot.info.kind = frame.kind;
        slot.info.avatar_index = avatar;
        // Assigning the alternative in place: a fixed-size copy, no allocation.
        if (frame.kind == FrameKind::Calc) {
            slot.frame = frame.calc;
        } else {
            slot.frame = frame.legacy;
        }
        ++tap->head;
    }
}

const CalcTapFrame* CalcTaps::next(int tap) {
    Tap* t = const_cast<Tap*>(find(tap));
    if (t == nullptr || t->tail == t->head) {
        return nullptr;
    }
    return &t->ring[size_t(t->tail++ % t->ring.size())];
}

size_t CalcTaps::pending(int tap) const {
    const Tap* t = find(tap);
    return t ? size_t(t->head - t->tail) : 0;
}

uint64_t CalcTaps::overflows(int tap) const {
    const Tap* t = find(tap);
    return t ? t->overflows : 0;
}

void CalcTaps::clear() {
    for (auto& tap : taps_) {
        if (tap) {
            tap->tail = tap->head;
        }
    }
}

} // namespace axis
