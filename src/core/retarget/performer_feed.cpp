#include "performer_feed.h"

#include "core/net/calc_taps.h"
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

PerformerFeed::PerformerFeed()
    : skeleton_(SourceSkeleton::standard(SkeletonKind::AxisStudio)), posed_(std::make_unique<PosedFrame>()),
      scratch_(std::make_unique<BvhFrame>()), recorded_(std::make_unique<AnyFrame>()) {
    record_bytes_.reserve(16 * 1024); // above any BVH frame: pops never grow it
}

PerformerFeed::~PerformerFeed() = default;

void PerformerFeed::set_skeleton(const SourceSkeleton& skeleton) {
    skeleton_ = skeleton;
    ++revision_;
    clear();
}

void PerformerFeed::clear() {
    handed_ = nullptr; // a new session may have a new receiver at the old one's address
    for (auto& live : live_) {
        live->valid = false;
    }
    taps_.clear();
}

void PerformerFeed::set_identity(FrameKind kind, uint32_t frame_index,
                                 const std::optional<Timecode>& timecode, const FrameInfo& info,
                                 PerformerFrame& out) {
    out.sequence = info.sequence;
    out.receive_ns = info.receive_ns;
    // String frames carry no frame index: their per-avatar sequence counts the same way.
    out.frame_index = kind == FrameKind::BvhString ? uint32_t(info.sequence) : frame_index;
    out.timecode = timecode;
}

void PerformerFeed::decode(const BvhFrame& frame, const FrameInfo& info, PerformerFrame& out) {
    set_identity(frame.kind, frame.frame_index, frame.timecode, info, out);
    pose_from_frame(skeleton_, frame, out.pose);
    ++decodes_;
    ++local_decodes_;
}

PerformerFeed::Live& PerformerFeed::live_slot(uint32_t avatar) {
    for (auto& live : live_) {
        if (live->avatar == avatar) {
            return *live;
        }
    }
    // Once per avatar and session: the only allocation of the live path.
    live_.push_back(std::make_unique<Live>());
    live_.back()->avatar = avatar;
    return *live_.back();
}

const PerformerFrame* PerformerFeed::offer_latest(const BvhFrame& frame, const FrameInfo& info) {
    Live& live = live_slot(info.avatar_index);
    if (!live.valid || live.frame.sequence != info.sequence) {
        decode(frame, info, live.frame);
        live.valid = true;
    }
    return &live.frame;
}

void PerformerFeed::hand_skeleton(Receiver& receiver) {
    if (handed_ != &receiver || handed_revision_ != revision_) {
        receiver.set_pose_skeleton(PoseSkeleton{revision_, skeleton_});
        handed_ = &receiver;
        handed_revision_ = revision_;
    }
}

const PerformerFrame* PerformerFeed::latest(Receiver& receiver, int64_t avatar) {
    if (avatar < 0 || avatar > int64_t(UINT32_MAX)) {
        return nullptr;
    }
    hand_skeleton(receiver);
    Live& live = live_slot(uint32_t(avatar));
    const uint64_t known = live.valid ? live.frame.sequence : 0; // sequences start at 1
    switch (receiver.latest_posed(uint32_t(avatar), known, revision_, *posed_, live.frame.pose, *scratch_)) {
    case LatestPosed::None:
        return nullptr;
    case LatestPosed::Unchanged:
        return &live.frame;
    case LatestPosed::Posed:
        set_identity(posed_->info.kind, posed_->frame_index, posed_->timecode, posed_->info, live.frame);
        ++decodes_;
        live.valid = true;
        return &live.frame;
    case LatestPosed::Raw:
        // Decoded with another skeleton (or before the receiver had this one): decode it here.
        return offer_latest(*scratch_, posed_->info);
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
            FrameInfo fixed = info;
            fixed.avatar_index = avatar;
            decode(frame.bvh, fixed, slot);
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
