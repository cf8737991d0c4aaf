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

glm::vec3 continuous_euler(const glm::vec3& e, const glm::vec3& previous) {
    // Every Tait-Bryan triple (a, b, c) has the twin (a + 180, 180 - b, c + 180) for the same rotation,
    // and each angle may move by whole turns: take the candidate nearest the previous frame, so that
    // curves in Blender / Axis Studio do not jump by 360 degrees or flip through the twin.
    glm::vec3 a = unwrap(e, previous);
    glm::vec3 b = unwrap(glm::vec3(e.x + 180.0f, 180.0f - e.y, e.z + 180.0f), previous);
    auto dist = [&](const glm::vec3& v) { return glm::dot(v - previous, v - previous); };
    return dist(b) < dist(a) ? b : a;
}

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
    if (source_mode_) {
        source_rotations_.reserve(size_t(frames) * kBoneCount);
        source_positions_.reserve(size_t(frames) * kBoneCount);
    }
}

bool TakeRecorder::note_frame(double time_s, uint32_t frame_index, float& take_time) {
    if (frames_ == 0) {
        start_time_ = time_s;
        take_time = 0;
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
        if (step > 1 && step < 0x80000000u) {
            gaps_.push_back(FrameGap{last_index_, frame_index, take_time});
            gap_frames_.push_back(frames_);
        }
        // A backwards jump (the sender restarted its counter) continues the count.
        stream_index_ += step < 0x80000000u ? step : 1;
    }
    frame_stream_index_.push_back(stream_index_);
    frame_receive_time_.push_back(double(take_time));
    last_index_ = frame_index;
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

bool TakeRecorder::stream_clock(double& offset_s, double& period_s) const {
    // Least squares of receive time over the stream's frame counter: network and scheduling jitter
    // (frames read in bursts) averages out, gaps keep their length.
    if (frames_ < 2) {
        return false;
    }
    double mean_i = 0, mean_t = 0;
    for (int f = 0; f < frames_; ++f) {
        mean_i += double(frame_stream_index_[size_t(f)]);
        mean_t += frame_receive_time_[size_t(f)];
    }
    mean_i /= frames_;
    mean_t /= frames_;
    double sii = 0, sit = 0;
    for (int f = 0; f < frames_; ++f) {
        const double di = double(frame_stream_index_[size_t(f)]) - mean_i;
        sii += di * di;
        sit += di * (frame_receive_time_[size_t(f)] - mean_t);
    }
    if (!(sii > 0) || !(sit > 0)) {
        return false;
    }
    period_s = sit / sii;
    offset_s = mean_t - period_s * mean_i;
    return true;
}

float TakeRecorder::frame_time(int frame) const {
    double offset = 0, period = 0;
    if (!stream_clock(offset, period)) {
        return float(frame_receive_time_[size_t(frame)]);
    }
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
        six[size_t(b)] = j.parent < 0 || !raw_.tracks[size_t(b)].position.empty();
        j.channels = axis_joint_channels(six[size_t(b)], default_order);
        out.joints.push_back(std::move(j));
    }
    out.frame_count = frames_;
    out.frame_time = mean_frame_time(frame_time_s);
    std::vector<glm::vec3> previous(static_cast<size_t>(bones));
    for (int f = 0; f < frames_; ++f) {
        for (int b = 0; b < bones; ++b) {
            const BoneTrack& track = raw_.tracks[size_t(b)];
            if (six[size_t(b)]) {
                const glm::vec3 p =
                    godot_to_axis_position(track.position.empty() ? target_.rests[size_t(b)].position
                                                                  : track.position[size_t(f)].value);
                out.motion.insert(out.motion.end(), {p.x, p.y, p.z});
            }
            glm::vec3 e =
                quat_to_euler(godot_to_axis_rotation(track.rotation[size_t(f)].value), default_order);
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
            glm::vec3 p = godot_to_axis_position(source_positions_[k]);
            glm::vec3 e = quat_to_euler(godot_to_axis_rotation(source_rotations_[k]), source_.order);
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
