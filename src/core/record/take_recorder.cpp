#include "take_recorder.h"

#include "core/retarget/axis_space.h"

#include <array>
#include <cmath>
#include <string>

namespace axis {

namespace {

// Reduces the keys between gaps separately and joins the segments with hold keys, so that playback
// shows the last pose before a gap until the first frame after it (nothing is invented in between).
template <class Key>
void reduce_across_gaps(std::vector<Key>& keys, const std::vector<FrameGap>& gaps, float bound) {
    std::vector<Key> out;
    out.reserve(keys.size() + gaps.size());
    std::vector<Key> segment;
    size_t begin = 0;
    for (size_t g = 0; g <= gaps.size(); ++g) {
        size_t end = begin;
        while (end < keys.size() && (g == gaps.size() || keys[end].time < gaps[g].time)) {
            ++end;
        }
        segment.assign(keys.begin() + long(begin), keys.begin() + long(end));
        reduce_keys(segment, bound);
        if (!out.empty() && !segment.empty()) {
            Key hold = out.back();
            const float room = (segment.front().time - hold.time) * 0.5f;
            hold.time = segment.front().time -
                        (room < TakeRecorder::kHoldSeconds ? room : TakeRecorder::kHoldSeconds);
            out.push_back(hold);
        }
        out.insert(out.end(), segment.begin(), segment.end());
        begin = end;
    }
    keys = std::move(out);
}

} // namespace

void TakeRecorder::begin_target(const TargetSkeleton& skeleton, const std::vector<int>& position_bones) {
    *this = TakeRecorder{};
    source_mode_ = false;
    target_ = skeleton;
    raw_.tracks.resize(size_t(skeleton.size()));
    position_track_.assign(size_t(skeleton.size()), position_bones.empty());
    for (int b = 0; b < skeleton.size(); ++b) {
        raw_.tracks[size_t(b)].bone = skeleton.names[size_t(b)];
    }
    for (int b : position_bones) {
        if (b >= 0 && b < skeleton.size()) {
            position_track_[size_t(b)] = true;
        }
    }
}

void TakeRecorder::begin_source(const SourceSkeleton& skeleton, bool record_offsets) {
    *this = TakeRecorder{};
    source_mode_ = true;
    source_ = skeleton;
    const BoneTable& table = bone_table(skeleton.kind);
    raw_.tracks.resize(kBoneCount);
    position_track_.assign(kBoneCount, record_offsets);
    position_track_[0] = true;
    for (int b = 0; b < kBoneCount; ++b) {
        raw_.tracks[size_t(b)].bone = std::string(table.names[size_t(b)]);
    }
}

void TakeRecorder::reserve(int frames) {
    for (size_t t = 0; t < raw_.tracks.size(); ++t) {
        raw_.tracks[t].rotation.reserve(size_t(frames));
        if (position_track_[t]) {
            raw_.tracks[t].position.reserve(size_t(frames));
        }
    }
    frame_stream_index_.reserve(size_t(frames));
    frame_receive_time_.reserve(size_t(frames));
    frame_index_.reserve(size_t(frames));
    if (source_mode_) {
        source_rotations_.reserve(size_t(frames) * kBoneCount);
        source_positions_.reserve(size_t(frames) * kBoneCount);
    }
}

bool TakeRecorder::note_frame(double time_s, uint32_t frame_index, float& take_time) {
    const FrameStep step = sequence_.step(frame_index);
    if (step == FrameStep::Repeat) {
        return false;
    }
    if (step == FrameStep::First) {
        start_time_ = time_s;
        take_time = 0;
    } else {
        // Frames of one network read share a receive time: the order is the frame_index's.
        take_time = float(time_s - start_time_);
        if (step == FrameStep::Next) {
            if (sequence_.missing() > 0) {
                gaps_.push_back(FrameGap{sequence_.previous(), frame_index, take_time});
                gap_frames_.push_back(frames_);
            }
            stream_index_ += uint64_t(sequence_.missing()) + 1;
        } else {
            // A new session (the sender restarted its counter) or a jump too long to be a gap:
            // the take goes on one frame later, and the pause is not fitted as frame periods.
            ++breaks_;
            stream_index_ += 1;
            session_start_ = stream_index_;
            period_fit_.new_session();
        }
    }
    period_fit_.add(double(stream_index_ - session_start_), double(take_time));
    frame_stream_index_.push_back(stream_index_);
    frame_receive_time_.push_back(double(take_time));
    frame_index_.push_back(frame_index);
    last_time_ = take_time;
    ++frames_;
    return true;
}

bool TakeRecorder::add_target_pose(double time_s, uint32_t frame_index, const TargetPose& pose) {
    if (source_mode_ || pose.local.size() != raw_.tracks.size()) {
        return false;
    }
    float t;
    if (!note_frame(time_s, frame_index, t)) {
        return false;
    }
    for (size_t b = 0; b < raw_.tracks.size(); ++b) {
        raw_.tracks[b].rotation.push_back(RotationKey{t, pose.local[b].rotation});
        if (position_track_[b]) {
            raw_.tracks[b].position.push_back(PositionKey{t, pose.local[b].position});
        }
    }
    return true;
}

bool TakeRecorder::add_source_pose(double time_s, uint32_t frame_index, const SourcePose& pose) {
    if (!source_mode_) {
        return false;
    }
    float t;
    if (!note_frame(time_s, frame_index, t)) {
        return false;
    }
    for (size_t b = 0; b < kBoneCount; ++b) {
        raw_.tracks[b].rotation.push_back(RotationKey{t, pose.local_rotation[b]});
        if (position_track_[b]) {
            raw_.tracks[b].position.push_back(PositionKey{t, pose.local_position[b]});
        }
    }
    source_rotations_.insert(source_rotations_.end(), pose.local_rotation.begin(), pose.local_rotation.end());
    source_positions_.insert(source_positions_.end(), pose.local_position.begin(), pose.local_position.end());
    return true;
}

float TakeRecorder::frame_time(int frame) const {
    // Frames that all came in one read share one receive time: the fallback period keeps their keys apart.
    const double fitted = period_fit_.period();
    const double period = fitted > 0 ? fitted : kFallbackFramePeriod;
    return float(period * double(frame_stream_index_[size_t(frame)] - frame_stream_index_[0]));
}

Take TakeRecorder::finish(const KeyReductionBounds& bounds) const {
    Take take = raw_;
    take.frame_count = frames_;
    take.gaps = gaps_;
    // Keys on the stream's own clock: frame k at period * (its frame counter - the first's).
    std::vector<float> times(static_cast<size_t>(frames_));
    for (int f = 0; f < frames_; ++f) {
        times[size_t(f)] = frame_time(f);
    }
    take.length = frames_ > 0 ? times.back() : 0;
    for (size_t g = 0; g < take.gaps.size(); ++g) {
        take.gaps[g].time = times[size_t(gap_frames_[g])];
    }
    for (BoneTrack& track : take.tracks) {
        for (size_t k = 0; k < track.rotation.size(); ++k) {
            track.rotation[k].time = times[k];
        }
        for (size_t k = 0; k < track.position.size(); ++k) {
            track.position[k].time = times[k];
        }
        reduce_across_gaps(track.rotation, take.gaps, bounds.rotation_degrees);
        reduce_across_gaps(track.position, take.gaps, bounds.position_metres);
    }
    return take;
}

double TakeRecorder::stream_period() const {
    return period_fit_.period();
}

bool TakeRecorder::export_bvh(BvhOutput& out, double frame_time_s, BvhExportReport* report,
                              std::string* error) const {
    auto fail = [&](const std::string& why) {
        if (error) {
            *error = why;
        }
        return false;
    };
    if (frames_ == 0) {
        return fail("the take has no frames");
    }
    BvhFile hierarchy;
    RotationOrder order = kDefaultRotationOrder;
    if (source_mode_) {
        hierarchy = source_bvh_hierarchy(source_);
        order = source_.order;
    } else {
        std::vector<bool> with_position(raw_.tracks.size());
        for (size_t b = 0; b < raw_.tracks.size(); ++b) {
            with_position[b] = !raw_.tracks[b].position.empty();
        }
        if (!target_bvh_hierarchy(target_, with_position, hierarchy, error)) {
            return false;
        }
    }
    BvhExport bvh;
    if (!bvh.begin(out, hierarchy, order, error)) {
        return false;
    }
    // Frame by frame, as they were recorded: the exporter holds one row, whatever the take's length.
    const size_t joints = hierarchy.joints.size();
    std::vector<glm::quat> rotations(joints);
    std::vector<glm::vec3> positions(joints);
    bool ok = true;
    for (int f = 0; f < frames_ && ok; ++f) {
        const double time = frame_receive_time_[size_t(f)];
        if (source_mode_) {
            const size_t k = size_t(f) * kBoneCount;
            ok = bvh.add(frame_index_[size_t(f)], time, source_rotations_.data() + k,
                         source_positions_.data() + k);
            continue;
        }
        for (size_t b = 0; b < joints; ++b) {
            const BoneTrack& track = raw_.tracks[b];
            rotations[b] = track.rotation[size_t(f)].value;
            positions[b] =
                track.position.empty() ? target_.rests[b].position : track.position[size_t(f)].value;
        }
        ok = bvh.add(frame_index_[size_t(f)], time, rotations.data(), positions.data());
    }
    ok = ok && bvh.finish(frame_time_s, kFallbackFramePeriod, error);
    if (report) {
        *report = bvh.report();
    }
    if (!ok && error && error->empty()) {
        *error = "cannot write the BVH";
    }
    return ok;
}

bool TakeRecorder::to_bvh(BvhFile& out, double frame_time_s, std::string* error) const {
    BvhStringOutput text;
    return export_bvh(text, frame_time_s, nullptr, error) && parse_bvh(text.text, out, error);
}

} // namespace axis
