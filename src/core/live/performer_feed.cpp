#include "performer_feed.h"

#include "core/live/calc_taps.h"
#include "core/net/receiver.h"

namespace {

// The protocol decoder, named apart from PerformerFeed::decode.
bool decode_frame(const axis::RawFrame& raw, axis::AnyFrame& out, std::string* error) {
    return axis::decode(raw, out, error);
}

} // namespace

namespace axis {

struct PerformerFeed::Live {
    uint32_t avatar = 0;
    bool valid = false;
    PerformerFrame frame;
};

namespace {
// A feed without a session poses taps with the receiver's default skeleton.
const SourceSkeleton& default_skeleton() {
    static const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    return skeleton;
}
} // namespace

PerformerFeed::PerformerFeed() : recorded_(std::make_unique<AnyFrame>()) {
    record_bytes_.reserve(16 * 1024); // above any BVH frame: pops never grow it
}

PerformerFeed::~PerformerFeed() = default;

void PerformerFeed::set_hub(std::shared_ptr<const PoseHub> hub) {
    hub_ = std::move(hub);
    clear();
}

const SourceSkeleton& PerformerFeed::skeleton() const {
    return hub_ ? hub_->skeleton() : default_skeleton();
}

void PerformerFeed::clear() {
    for (auto& live : live_) {
        live->valid = false;
    }
    taps_.clear();
}

PerformerFeed::Live& PerformerFeed::live_slot(uint32_t avatar) {
    for (auto& live : live_) {
        if (live->avatar == avatar) {
            return *live;
        }
    }
    // Once per avatar: the only allocation of the live path.
    live_.push_back(std::make_unique<Live>());
    live_.back()->avatar = avatar;
    return *live_.back();
}

const PerformerFrame* PerformerFeed::latest(int64_t avatar) {
    if (!hub_ || avatar < 0 || avatar > int64_t(UINT32_MAX)) {
        return nullptr;
    }
    Live& live = live_slot(uint32_t(avatar));
    const uint64_t known = live.valid ? live.frame.sequence : 0; // sequences start at 1
    switch (hub_->latest(uint32_t(avatar), known, live.frame)) {
    case LatestPose::None:
        return nullptr;
    case LatestPose::Unchanged:
        return &live.frame;
    case LatestPose::Fresh:
        live.valid = true;
        return &live.frame;
    }
    return nullptr;
}

int PerformerFeed::open_tap(uint32_t avatar) {
    return taps_.open(avatar, kTapFrames, true);
}

void PerformerFeed::close_tap(int tap) {
    taps_.close(tap);
}

void PerformerFeed::offer_recorded(const AnyFrame& frame, const FrameInfo& info) {
    if (frame.kind != FrameKind::Bvh && frame.kind != FrameKind::BvhString) {
        return;
    }
    const uint32_t avatar = frame.avatar_index();
    const PerformerFrame* decoded = nullptr;
    taps_.push(avatar, [&](PerformerFrame& slot) {
        if (decoded) {
            slot = *decoded; // decoded once per frame, copied to the other taps of the avatar
        } else {
            pose_frame(skeleton(), frame.bvh, info, slot);
            ++decodes_;
            decoded = &slot;
        }
    });
}

void PerformerFeed::drain(Receiver& receiver, CalcTaps* calc) {
    FrameInfo info;
    while (receiver.pop_recorded_raw(record_bytes_, &info)) {
        // Only the frames somebody records are decoded: untapped avatars cost a copy, not a decode.
        const bool motion = info.kind == FrameKind::Bvh || info.kind == FrameKind::BvhString;
        const bool wanted =
            motion ? taps_.wants(info.avatar_index) : calc != nullptr && calc->wants(info.avatar_index);
        if (!wanted) {
            continue;
        }
        const RawFrame raw{info.kind, record_bytes_.data(), record_bytes_.size()};
        if (!decode_frame(raw, *recorded_, nullptr)) {
            continue;
        }
        if (motion) {
            offer_recorded(*recorded_, info);
        } else {
            calc->offer(*recorded_, info);
        }
    }
}

const PerformerFrame* PerformerFeed::next(int tap) {
    return taps_.next(tap);
}

uint64_t PerformerFeed::tap_overflows(int tap) const {
    return taps_.overflows(tap);
}

} // namespace axis
