// Records a take from retargeted target poses (for an Animation on the rig) or from source poses
// (Axis bone names; can also be written as a BVH file on the source skeleton).
//
//   axis::TakeRecorder rec;
//   rec.begin_target(target_skeleton, {hips, root});       // position tracks only where they move
//   each frame: rec.add_target_pose(time_s, frame.frame_index, out_pose);
//   axis::Take take = rec.finish();                        // key-reduced, gaps reported
//
// Recording appends to vectors (it allocates); reserve() beforehand for long takes.
#pragma once

#include "applied_pose.h"
#include "bvh_export.h"
#include "core/io/bvh_file.h"
#include "core/retarget/source_pose.h"
#include "core/retarget/target_skeleton.h"
#include "key_reduction.h"
#include "take.h"

#include <vector>

namespace axis {

class TakeRecorder {
  public:
    static constexpr float kHoldSeconds = 0.0005f;

    // Position tracks for `position_bones` only (empty: every bone).
    void begin_target(const TargetSkeleton& skeleton, const std::vector<int>& position_bones = {});
    // Axis bone names; Hips gets a position track, and with record_offsets every bone does.
    void begin_source(const SourceSkeleton& skeleton, bool record_offsets = false);
    void reserve(int frames);

    // Frames are taken by frame_index (FrameSequence, the rule BVH export follows), not by time:
    // false (and nothing recorded) for a repeated frame_index. A break (a new session, or a jump
    // beyond kMaxFilledFrames) continues the take one frame period after the last frame.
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

    // The take with keys reduced within `bounds` (bounds of 0 keep every key), keyed on the stream
    // clock (stream_period()). Across a gap in
    // frame_index the pose steps instead of blending: each segment is reduced on its own and a hold
    // key (the last value before the gap, kHoldSeconds before the first frame after it) joins them.
    Take finish(const KeyReductionBounds& bounds = {}) const;

    // The take through the BVH exporter (bvh_export.h: the same rules as `axis-mocap bvh`): a source
    // take on the source skeleton, 6 channels per joint (cm, degrees in the skeleton's rotation
    // order); a target take on the rig, its bones (one root), rest positions as offsets, the root
    // and the position-tracked bones with 6 channels, the others with 3 (YXZ), local pose rotations.
    // Frame time: `frame_time_s` when > 0, else the fitted stream period, else kFallbackFramePeriod.
    bool export_bvh(BvhOutput& out, double frame_time_s = 0, BvhExportReport* report = nullptr,
                    std::string* error = nullptr) const;
    // The same, into memory.
    bool to_bvh(BvhFile& out, double frame_time_s = 0, std::string* error = nullptr) const;

  private:
    bool note_frame(double time_s, uint32_t frame_index, float& take_time);
    float frame_time(int frame) const;

    bool source_mode_ = false;
    SourceSkeleton source_;
    TargetSkeleton target_;
    double start_time_ = 0;
    float last_time_ = 0;
    int frames_ = 0;
    FrameSequence sequence_;
    StreamPeriodFit period_fit_;
    uint64_t session_start_ = 0; // stream_index_ of the session's first frame
    uint64_t breaks_ = 0;
    std::vector<FrameGap> gaps_;
    std::vector<int> gap_frames_;              // per gap: the ordinal of the frame after it
    uint64_t stream_index_ = 0;                // the frame counter, unwrapped, from the first frame
    std::vector<uint64_t> frame_stream_index_; // per recorded frame
    std::vector<double> frame_receive_time_;   // per recorded frame, seconds from the first
    std::vector<uint32_t> frame_index_;        // per recorded frame, as the stream sent it
    Take raw_;                                 // every key, reduced in finish()
    std::vector<bool> position_track_;         // per track
    std::vector<glm::quat> source_rotations_;  // frames x 59 local rotations (source mode, for BVH)
    std::vector<glm::vec3> source_positions_;  // frames x 59 local positions, metres
};

} // namespace axis
