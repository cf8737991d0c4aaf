#include "take_recorder.h"

#include "core/retarget/axis_space.h"

#include <string>

namespace axis {

namespace {

// A segment's first key after a gap gets a hold key before it (the last value before the gap), so
// that playback shows the last pose before a gap until the first frame after it.
template <class Key> std::vector<Key> with_holds(const KeyStreamReducer<Key>& reducer, double period) {
    const std::vector<Key>& keys = reducer.keys();
    const std::vector<size_t>& starts = reducer.segment_starts();
    std::vector<Key> out;
    out.reserve(keys.size() + starts.size());
    size_t next = 0;
    for (size_t k = 0; k < keys.size(); ++k) {
        Key key = keys[k];
        key.time = float(period * double(key.time)); // stream frames -> seconds on the stream clock
        if (next < starts.size() && starts[next] == k) {
            ++next;
            if (!out.empty()) {
                Key hold = out.back();
                const float room = (key.time - hold.time) * 0.5f;
                hold.time =
                    key.time - (room < TakeRecorder::kHoldSeconds ? room : TakeRecorder::kHoldSeconds);
                out.push_back(hold);
            }
        }
        out.push_back(key);
    }
    return out;
}

} // namespace

void TakeRecorder::begin_tracks(const std::vector<std::string>& names, const KeyReductionBounds& bounds) {
    names_ = names;
    rotations_.resize(names.size());
    positions_.resize(names.size());
    for (size_t t = 0; t < names.size(); ++t) {
        rotations_[t].begin(bounds.rotation_degrees);
        positions_[t].begin(bounds.position_metres);
    }
}

void TakeRecorder::begin_target(const TargetSkeleton& skeleton, const std::vector<int>& position_bones,
                                const KeyReductionBounds& bounds, bool keep_frames) {
    *this = TakeRecorder{};
    source_mode_ = false;
    keep_frames_ = keep_frames;
    target_ = skeleton;
    begin_tracks(skeleton.names, bounds);
    position_track_.assign(size_t(skeleton.size()), position_bones.empty());
    for (int b : position_bones) {
        if (b >= 0 && b < skeleton.size()) {
            position_track_[size_t(b)] = true;
        }
    }
}

void TakeRecorder::begin_source(const SourceSkeleton& skeleton, bool record_offsets,
                                const KeyReductionBounds& bounds) {
    *this = TakeRecorder{};
    source_mode_ = true;
    keep_frames_ = true;
    source_ = skeleton;
    const BoneTable& table = bone_table(skeleton.kind);
    std::vector<std::string> names;
    for (int b = 0; b < kBoneCount; ++b) {
        names.emplace_back(table.names[size_t(b)]);
    }
    begin_tracks(names, bounds);
    position_track_.assign(kBoneCount, record_offsets);
    position_track_[0] = true;
}

void TakeRecorder::reserve(int frames) {
    if (keep_frames_) {
        frame_rotations_.reserve(size_t(frames) * names_.size());
        frame_positions_.reserve(size_t(frames) * names_.size());
        frame_index_.reserve(size_t(frames));
        frame_receive_time_.reserve(size_t(frames));
    }
}

void TakeRecorder::end_segments() {
    // Each side of a gap or break is reduced on its own.
    for (size_t t = 0; t < names_.size(); ++t) {
        rotations_[t].end_segment();
        if (position_track_[t]) {
            positions_[t].end_segment();
        }
    }
}

bool TakeRecorder::note_frame(double time_s, uint32_t frame_index) {
    const FrameStep step = sequence_.step(frame_index);
    if (step == FrameStep::Repeat) {
        return false;
    }
    double take_time = 0;
    if (step == FrameStep::First) {
        start_time_ = time_s;
    } else {
        // Frames of one network read share a receive time: the order is the frame_index's.
        take_time = time_s - start_time_;
        if (step == FrameStep::Next) {
            stream_index_ += uint64_t(sequence_.missing()) + 1;
            if (sequence_.missing() > 0) {
                gaps_.push_back(FrameGap{sequence_.previous(), frame_index, float(take_time)});
                gap_stream_index_.push_back(stream_index_);
                end_segments();
            }
        } else {
            // A new session (the sender restarted its counter) or a jump too long to be a gap:
            // the take goes on one frame later, and the pause is not fitted as frame periods.
            ++breaks_;
            stream_index_ += 1;
            session_start_ = stream_index_;
            period_fit_.new_session();
            end_segments();
        }
    }
    period_fit_.add(double(stream_index_ - session_start_), take_time);
    if (keep_frames_) {
        frame_index_.push_back(frame_index);
        frame_receive_time_.push_back(take_time);
    }
    ++frames_;
    return true;
}

void TakeRecorder::add_keys(size_t track, const glm::quat& rotation, const glm::vec3& position) {
    // Keyed on the stream's frame counter (exact in float up to 2^24 frames): the reduction's
    // decisions do not depend on the time unit, and seconds need the clock fitted at the end.
    const float t = float(stream_index_);
    rotations_[track].push(RotationKey{t, rotation});
    if (position_track_[track]) {
        positions_[track].push(PositionKey{t, position});
    }
    if (keep_frames_) {
        frame_rotations_.push_back(rotation);
        frame_positions_.push_back(position);
    }
}

bool TakeRecorder::add_target_pose(double time_s, uint32_t frame_index, const TargetPose& pose) {
    if (source_mode_ || pose.local.size() != names_.size()) {
        return false;
    }
    if (!note_frame(time_s, frame_index)) {
        return false;
    }
    for (size_t b = 0; b < names_.size(); ++b) {
        add_keys(b, pose.local[b].rotation, pose.local[b].position);
    }
    return true;
}

bool TakeRecorder::add_source_pose(double time_s, uint32_t frame_index, const SourcePose& pose) {
    if (!source_mode_) {
        return false;
    }
    if (!note_frame(time_s, frame_index)) {
        return false;
    }
    for (size_t b = 0; b < kBoneCount; ++b) {
        add_keys(b, pose.local_rotation[b], pose.local_position[b]);
    }
    return true;
}

double TakeRecorder::stream_period() const {
    return period_fit_.period();
}

double TakeRecorder::clock_period() const {
    // Frames that all came in one read share one receive time: the fallback keeps their keys apart.
    const double fitted = period_fit_.period();
    return fitted > 0 ? fitted : kFallbackFramePeriod;
}

double TakeRecorder::length() const {
    return frames_ > 0 ? double(float(clock_period() * double(stream_index_))) : 0;
}

Take TakeRecorder::finish() const {
    Take take;
    take.frame_count = frames_;
    take.gaps = gaps_;
    // Keys on the stream's own clock: frame k at period * (its frame counter - the first's).
    const double period = clock_period();
    take.length = float(length());
    for (size_t g = 0; g < take.gaps.size(); ++g) {
        take.gaps[g].time = float(period * double(gap_stream_index_[g]));
    }
    take.tracks.resize(names_.size());
    for (size_t t = 0; t < names_.size(); ++t) {
        BoneTrack& track = take.tracks[t];
        track.bone = names_[t];
        KeyStreamReducer<RotationKey> rotation = rotations_[t]; // finished on a copy: a window's worth
        rotation.end_segment();
        track.rotation = with_holds(rotation, period);
        if (position_track_[t]) {
            KeyStreamReducer<PositionKey> position = positions_[t];
            position.end_segment();
            track.position = with_holds(position, period);
        }
    }
    return take;
}

size_t TakeRecorder::memory_bytes() const {
    size_t bytes =
        frame_rotations_.capacity() * sizeof(glm::quat) + frame_positions_.capacity() * sizeof(glm::vec3) +
        frame_index_.capacity() * sizeof(uint32_t) + frame_receive_time_.capacity() * sizeof(double) +
        gaps_.capacity() * (sizeof(FrameGap) + sizeof(uint64_t));
    for (size_t t = 0; t < names_.size(); ++t) {
        bytes += rotations_[t].memory_bytes() + positions_[t].memory_bytes();
    }
    return bytes;
}

size_t TakeRecorder::reduced_keys() const {
    size_t keys = 0;
    for (size_t t = 0; t < names_.size(); ++t) {
        keys += rotations_[t].keys().size() + positions_[t].keys().size();
    }
    return keys;
}

uint64_t TakeRecorder::window_cuts() const {
    uint64_t cuts = 0;
    for (size_t t = 0; t < names_.size(); ++t) {
        cuts += rotations_[t].window_cuts() + positions_[t].window_cuts();
    }
    return cuts;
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
    if (!keep_frames_) {
        return fail("the take did not keep its frames (TakeRecorder::begin_target with keep_frames)");
    }
    BvhFile hierarchy;
    RotationOrder order = kDefaultRotationOrder;
    if (source_mode_) {
        hierarchy = source_bvh_hierarchy(source_);
        order = source_.order;
    } else if (!target_bvh_hierarchy(target_, position_track_, hierarchy, error)) {
        return false;
    }
    BvhExport bvh;
    if (!bvh.begin(out, hierarchy, order, error)) {
        return false;
    }
    // Frame by frame, as they were recorded: the exporter holds one row, whatever the take's length.
    const size_t joints = hierarchy.joints.size();
    std::vector<glm::vec3> positions(joints);
    bool ok = true;
    for (int f = 0; f < frames_ && ok; ++f) {
        const size_t k = size_t(f) * names_.size();
        const glm::vec3* frame_positions = frame_positions_.data() + k;
        if (!source_mode_) {
            // Bones without a position track keep their rest position.
            for (size_t b = 0; b < joints; ++b) {
                positions[b] = position_track_[b] ? frame_positions_[k + b] : target_.rests[b].position;
            }
            frame_positions = positions.data();
        }
        ok = bvh.add(frame_index_[size_t(f)], frame_receive_time_[size_t(f)], frame_rotations_.data() + k,
                     frame_positions);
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
