#include "take_recorder.h"

#include "core/retarget/axis_space.h"

#include <array>
#include <cmath>
#include <string>

namespace axis {

namespace {

float nearest_turn(float angle, float reference) {
    return angle + 360.0f * std::round((reference - angle) / 360.0f);
}

glm::vec3 unwrap(glm::vec3 e, const glm::vec3& previous) {
    for (int i = 0; i < 3; ++i) {
        e[i] = nearest_turn(e[i], previous[i]);
    }
    return e;
}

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

glm::vec3 continuous_euler(const glm::vec3& e, const glm::vec3& previous) {
    // Every Tait-Bryan triple (a, b, c) has the twin (a + 180, 180 - b, c + 180) for the same rotation,
    // and each angle may move by whole turns: take the candidate nearest the previous frame, so that
    // curves in Blender / Axis Studio do not jump by 360 degrees or flip through the twin.
    glm::vec3 a = unwrap(e, previous);
    glm::vec3 b = unwrap(glm::vec3(e.x + 180.0f, 180.0f - e.y, e.z + 180.0f), previous);
    auto dist = [&](const glm::vec3& v) { return glm::dot(v - previous, v - previous); };
    return dist(b) < dist(a) ? b : a;
}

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
    }
}

bool TakeRecorder::note_frame(double time_s, uint32_t frame_index) {
    float take_time = 0;
    if (frames_ == 0) {
        start_time_ = time_s;
    } else {
        if (frame_index == last_index_) {
            return false;
        }
        take_time = float(time_s - start_time_);
        if (!(take_time > last_time_)) {
            return false;
        }
        // Unsigned difference, so a wrap of the u32 counter is not a gap of 4 billion frames.
        uint32_t step = frame_index - last_index_;
        // A backwards jump (the sender restarted its counter) continues the count.
        stream_index_ += step < 0x80000000u ? step : 1;
        if (step > 1 && step < 0x80000000u) {
            gaps_.push_back(FrameGap{last_index_, frame_index, take_time});
            gap_stream_index_.push_back(stream_index_);
            // Each side of a gap is reduced on its own.
            for (size_t t = 0; t < names_.size(); ++t) {
                rotations_[t].end_segment();
                if (position_track_[t]) {
                    positions_[t].end_segment();
                }
            }
        }
    }
    // Welford's update of the receive-time-over-counter fit: stable whatever the take's length.
    const double x = double(stream_index_);
    const double y = double(take_time);
    const double n = double(frames_ + 1);
    const double dx = x - mean_index_;
    mean_index_ += dx / n;
    mean_time_ += (y - mean_time_) / n;
    index_m2_ += dx * (x - mean_index_);
    index_time_c_ += dx * (y - mean_time_);
    last_index_ = frame_index;
    last_time_ = take_time;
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

bool TakeRecorder::stream_clock(double& offset_s, double& period_s) const {
    // Least squares of receive time over the stream's frame counter: network and scheduling jitter
    // (frames read in bursts) averages out, gaps keep their length.
    if (frames_ < 2 || !(index_m2_ > 0) || !(index_time_c_ > 0)) {
        return false;
    }
    period_s = index_time_c_ / index_m2_;
    offset_s = mean_time_ - period_s * mean_index_;
    return true;
}

double TakeRecorder::clock_period() const {
    double offset = 0, period = 0;
    if (!stream_clock(offset, period)) {
        period = stream_index_ > 0 ? double(last_time_) / double(stream_index_) : 0;
    }
    return period;
}

double TakeRecorder::length() const {
    return double(float(clock_period() * double(stream_index_)));
}

Take TakeRecorder::finish() const {
    Take take;
    take.frame_count = frames_;
    take.gaps = gaps_;
    // Keys on the stream's own clock: frame k at period * (its frame counter - the first's).
    const double period = clock_period();
    take.length = frames_ > 0 ? float(period * double(stream_index_)) : 0;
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
    size_t bytes = frame_rotations_.capacity() * sizeof(glm::quat) +
                   frame_positions_.capacity() * sizeof(glm::vec3) +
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

double TakeRecorder::stream_period() const {
    double offset = 0, period = 0;
    return stream_clock(offset, period) ? period : 0;
}

double TakeRecorder::mean_frame_time(double given) const {
    const double period = stream_period();
    return given > 0 ? given : period > 0 ? period : 1.0 / 60;
}

bool TakeRecorder::target_to_bvh(BvhFile& out, double frame_time_s, std::string* error) const {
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
    const int bones = target_.size();
    int roots = 0;
    for (int b = 0; b < bones; ++b) {
        roots += target_.parents[size_t(b)] < 0;
    }
    if (bones == 0 || roots != 1) {
        return fail("BVH needs a rig with exactly one root bone (this one has " + std::to_string(roots) +
                    ")");
    }
    const auto default_order = kDefaultRotationOrder;
    out = BvhFile{};
    std::vector<bool> six(static_cast<size_t>(bones));
    for (int b = 0; b < bones; ++b) {
        BvhJoint j;
        j.name = target_.names[size_t(b)];
        j.parent = target_.parents[size_t(b)];
        j.offset = godot_to_axis_position(target_.rests[size_t(b)].position);
        six[size_t(b)] = j.parent < 0 || position_track_[size_t(b)];
        j.channels = axis_joint_channels(six[size_t(b)], default_order);
        out.joints.push_back(std::move(j));
    }
    out.frame_count = frames_;
    out.frame_time = mean_frame_time(frame_time_s);
    std::vector<glm::vec3> previous(static_cast<size_t>(bones));
    for (int f = 0; f < frames_; ++f) {
        for (int b = 0; b < bones; ++b) {
            const size_t k = size_t(f) * size_t(bones) + size_t(b);
            if (six[size_t(b)]) {
                const glm::vec3 p = godot_to_axis_position(
                    position_track_[size_t(b)] ? frame_positions_[k] : target_.rests[size_t(b)].position);
                out.motion.insert(out.motion.end(), {p.x, p.y, p.z});
            }
            glm::vec3 e = quat_to_euler(godot_to_axis_rotation(frame_rotations_[k]), default_order);
            if (f > 0) {
                e = continuous_euler(e, previous[size_t(b)]);
            }
            previous[size_t(b)] = e;
            out.motion.insert(out.motion.end(), {e.x, e.y, e.z});
        }
    }
    return true;
}

bool TakeRecorder::to_bvh(BvhFile& out, double frame_time_s, std::string* error) const {
    if (!source_mode_) {
        return target_to_bvh(out, frame_time_s, error);
    }
    const BoneTable& table = bone_table(source_.kind);
    out = BvhFile{};
    const std::vector<BvhChannel> channels = axis_joint_channels(true, source_.order);
    // The bone table is in depth-first order, which is what BVH files need.
    for (int b = 0; b < kBoneCount; ++b) {
        BvhJoint j;
        j.name = std::string(table.names[size_t(b)]);
        j.parent = source_.parents[size_t(b)];
        j.offset = godot_to_axis_position(source_.rest_offsets[size_t(b)]);
        j.channels = channels;
        out.joints.push_back(std::move(j));
    }
    out.frame_count = frames_;
    out.frame_time = mean_frame_time(frame_time_s);
    out.motion.reserve(size_t(frames_) * kBoneCount * 6);
    std::array<glm::vec3, kBoneCount> previous{};
    for (int f = 0; f < frames_; ++f) {
        for (int b = 0; b < kBoneCount; ++b) {
            size_t k = size_t(f) * kBoneCount + size_t(b);
            glm::vec3 p = godot_to_axis_position(frame_positions_[k]);
            glm::vec3 e = quat_to_euler(godot_to_axis_rotation(frame_rotations_[k]), source_.order);
            if (f > 0) {
                e = continuous_euler(e, previous[size_t(b)]);
            }
            previous[size_t(b)] = e;
            out.motion.insert(out.motion.end(), {p.x, p.y, p.z, e.x, e.y, e.z});
        }
    }
    return true;
}

} // namespace axis
