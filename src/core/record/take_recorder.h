// Records a take from retargeted target poses (for an Animation on the rig) or from source poses
// (Axis bone names; can also be written as a BVH file on the source skeleton).
//
//   axis::TakeRecorder rec;
//   rec.begin_target(target_skeleton, {hips, root}, bounds); // position tracks only where they move
//   each frame: rec.add_target_pose(time_s, frame.frame_index, out_pose);
//   axis::Take take = rec.finish();                          // key-reduced, gaps reported
//
// Keys are reduced as frames arrive (KeyStreamReducer, the decisions of reduce_keys on the whole
// take), so a take holds its reduced keys plus a small window, whatever its length. Only a take
// that is to become a BVH keeps every frame: source takes, and target takes begun with keep_frames.
// Recording appends to vectors (it allocates now and then, amortised); not thread-safe, but a
// recorder may be moved to another thread to finish().
#pragma once

#include "applied_pose.h"
#include "bvh_export.h"
#include "core/io/bvh_file.h"
#include "core/retarget/source_pose.h"
#include "core/retarget/target_skeleton.h"
#include "frame_sequence.h"
#include "key_reduction.h"
#include "key_stream_reducer.h"
#include "stream_period.h"
#include "take.h"

#include <vector>

namespace axis {

class TakeRecorder {
  public:
    static constexpr float kHoldSeconds = 0.0005f;

    // Position tracks for `position_bones` only (empty: every bone). `bounds` of 0 keep every key;
    // keep_frames keeps every frame for export_bvh().
    void begin_target(const TargetSkeleton& skeleton, const std::vector<int>& position_bones = {},
                      const KeyReductionBounds& bounds = {}, bool keep_frames = false);
    // Axis bone names; Hips gets a position track, and with record_offsets every bone does. Every
    // frame is kept (a source take is for BVH).
    void begin_source(const SourceSkeleton& skeleton, bool record_offsets = false,
                      const KeyReductionBounds& bounds = {});
    // Room for `frames` kept frames (takes that keep frames only).
    void reserve(int frames);

    // Frames are taken by frame_index (FrameSequence, the rule BVH export follows), not by time:
    // false (and nothing recorded) for a repeated frame_index. A break (a new session, or a jump
    // beyond kMaxFilledFrames) continues the take one frame period after the last frame, and the
    // pose steps there as across a gap.
    bool add_target_pose(double time_s, uint32_t frame_index, const TargetPose& pose);
    bool add_source_pose(double time_s, uint32_t frame_index, const SourcePose& pose);
    bool add_applied(const AppliedPose& applied) {
        return add_target_pose(applied.time_s, applied.frame_index, applied.pose);
    }

    int frame_count() const { return frames_; }
    // Seconds per stream frame, fitted to the receive times over the frame counter, each session
    // apart (StreamPeriodFit; 0 when the times give none). finish() keys every frame on this clock
    // (kFallbackFramePeriod without one), so bursty arrival does not bunch keys.
    double stream_period() const;
    const std::vector<FrameGap>& gaps() const { return gaps_; }
    // Breaks in frame_index met so far (new sessions and jumps beyond kMaxFilledFrames).
    uint64_t breaks() const { return breaks_; }
    // The take's length on the stream clock: what finish() gives as Take::length.
    double length() const;
    // Heap bytes the take holds: reduced keys, reduction windows, kept frames.
    size_t memory_bytes() const;
    // Keys kept so far over all tracks (the reduction's output), and window cuts (see
    // KeyStreamReducer: each adds a key to what reduce_keys would keep).
    size_t reduced_keys() const;
    uint64_t window_cuts() const;

    // The take, keys reduced within the bounds given to begin_*, keyed on the stream clock
    // (stream_period()). Across a gap or a break in frame_index the pose steps instead of
    // blending: each segment is reduced on its own and a hold key (the last value before the gap,
    // kHoldSeconds before the first frame after it) joins them. Leaves the recorder as it is.
    Take finish() const;

    // The take through the BVH exporter (bvh_export.h: the same rules as `axis-mocap bvh`): a source
    // take on the source skeleton, 6 channels per joint (cm, degrees in the skeleton's rotation
    // order); a target take (begun with keep_frames) on the rig, its bones (one root), rest
    // positions as offsets, the root and the position-tracked bones with 6 channels, the others
    // with 3 (YXZ), local pose rotations.
    // Frame time: `frame_time_s` when > 0, else the fitted stream period, else kFallbackFramePeriod.
    bool export_bvh(BvhOutput& out, double frame_time_s = 0, BvhExportReport* report = nullptr,
                    std::string* error = nullptr) const;
    // The same, into memory.
    bool to_bvh(BvhFile& out, double frame_time_s = 0, std::string* error = nullptr) const;

  private:
    void begin_tracks(const std::vector<std::string>& names, const KeyReductionBounds& bounds);
    bool note_frame(double time_s, uint32_t frame_index);
    void end_segments();
    void add_keys(size_t track, const glm::quat& rotation, const glm::vec3& position);
    double clock_period() const; // stream_period(), or kFallbackFramePeriod without one

    bool source_mode_ = false;
    bool keep_frames_ = false;
    SourceSkeleton source_;
    TargetSkeleton target_;
    double start_time_ = 0;
    int frames_ = 0;
    FrameSequence sequence_;
    StreamPeriodFit period_fit_;
    uint64_t session_start_ = 0; // stream_index_ of the session's first frame
    uint64_t breaks_ = 0;
    std::vector<FrameGap> gaps_;
    std::vector<uint64_t> gap_stream_index_; // per gap: the counter of the frame after it
    uint64_t stream_index_ = 0;              // the frame counter, unwrapped, from the first frame
    std::vector<std::string> names_;         // per track
    std::vector<bool> position_track_;       // per track
    std::vector<KeyStreamReducer<RotationKey>> rotations_; // per track, keyed on the counter
    std::vector<KeyStreamReducer<PositionKey>> positions_; // per track (position tracks only)
    // Kept frames (keep_frames_ only, for BVH): frames x tracks local rotations and positions
    // (metres), and per frame its frame_index and receive time (seconds from the first).
    std::vector<glm::quat> frame_rotations_;
    std::vector<glm::vec3> frame_positions_;
    std::vector<uint32_t> frame_index_;
    std::vector<double> frame_receive_time_;
};

} // namespace axis
