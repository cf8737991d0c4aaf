// The one BVH exporter of takes: `axis-mocap bvh` and AxisMocapRecorder's export_bvh (on the
// performer's skeleton or, with bvh_on_rig, on the rig's) push their frames through it.
//
//   axis::BvhFileOutput file;  file.open("take.bvh");
//   axis::BvhExport bvh;       bvh.begin(file, axis::source_bvh_hierarchy(skeleton), skeleton.order);
//   each decoded frame:        bvh.add(frame_index, receive_time_s, rotations, positions);
//   bvh.finish(0, 1.0 / 60);   file.close();   bvh.report().describe();
//
// Rules (docs/cli.md "bvh"):
// - one BVH frame per decoded frame, in the order FrameSequence gives (frame_index within a
//   session, never the receive time); a repeated frame_index is skipped and counted;
// - a gap of up to kMaxFilledFrames missing frames repeats the pose before it, once per missing
//   frame, so the file keeps the stream's timing; the fill is counted;
// - a break (an index that goes back, or a gap beyond the bound) starts a new segment in the
//   same file, right after the last frame of the one before, and is reported (where, and the
//   frame_index on both sides);
// - a non-finite value is replaced by the last finite value of the same channel (rotations: the
//   joint's last finite rotation, all three angles), before the Euler angles are made continuous,
//   so it cannot spread to later frames; counted;
// - the frame time is the stream's period fitted to the receive times (StreamPeriodFit) unless
//   given.
// Frames are written as they come (BvhMotionWriter): memory does not grow with the take.
#pragma once

#include "core/io/bvh_motion_writer.h"
#include "core/retarget/source_skeleton.h"
#include "core/retarget/target_skeleton.h"
#include "frame_sequence.h"
#include "stream_period.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace axis {

// Channel-order degrees for the same rotation as `euler`, chosen nearest to `previous` (whole turns
// and the Tait-Bryan twin), for Euler curves without jumps.
glm::vec3 continuous_euler(const glm::vec3& euler, const glm::vec3& previous);

struct BvhBreak {
    uint64_t frame = 0; // the BVH frame (from 0) that starts the new segment
    uint32_t from = 0;  // frame_index of the frame before it
    uint32_t to = 0;    // frame_index of the frame that starts it
};

struct BvhExportReport {
    static constexpr size_t kListedBreaks = 8; // breaks listed by describe(); all are counted
    enum class FrameTime : uint8_t { Given, Fitted, Fallback };

    uint64_t frames = 0;                 // BVH frames written: stream frames + filled
    uint64_t filled = 0;                 // rows repeating the pose before a gap, one per missing frame
    uint64_t repeated = 0;               // frames skipped for a repeated frame_index
    uint64_t breaks = 0;                 // segments after the first
    std::vector<BvhBreak> listed_breaks; // the first kListedBreaks
    uint64_t held_values = 0;            // channel values that were not finite, held from the last finite
    uint64_t held_frames = 0;            // frames with at least one
    double frame_time = 0;
    FrameTime frame_time_source = FrameTime::Given;

    uint64_t segments() const { return frames > 0 ? breaks + 1 : 0; }
    // "300 frames (0 missing filled), 2 segments (frame_index 1099 -> 0 at frame 100), 3
    // non-finite values held (1 frame), 1 repeated frame_index skipped": the parts after the fill
    // only when they are not zero. The one wording of the CLI and the recorder.
    std::string describe() const;
};

// The performer's skeleton as BVH: the 59 joints in bone-table (depth-first) order, offsets in
// cm, 6 channels each (position, then rotation in skeleton.order).
BvhFile source_bvh_hierarchy(const SourceSkeleton& skeleton);
// A rig as BVH: its bones (exactly one root), rest positions as offsets; 6 channels (position and
// YXZ rotation) for the root and the bones flagged in `with_position`, 3 for the others.
bool target_bvh_hierarchy(const TargetSkeleton& skeleton, const std::vector<bool>& with_position,
                          BvhFile& out, std::string* error = nullptr);

class BvhExport {
  public:
    // `file`: the joints and their channels (its motion is ignored), in the order of the poses
    // add() takes: each joint has 6 channels (X Y Z position, then the rotations in `order`) or 3
    // (the rotations). Writes the hierarchy.
    bool begin(BvhOutput& out, const BvhFile& file, RotationOrder order, std::string* error = nullptr);
    // One decoded frame: per joint of `file`, the local rotation and position in Godot space
    // (metres; positions of 3-channel joints are ignored). receive_time_s: any clock, for the frame
    // time fit (NaN when there is none). False when writing failed.
    bool add(uint32_t frame_index, double receive_time_s, const glm::quat* rotations,
             const glm::vec3* positions);
    // Patches in the frame count and the frame time: `frame_time_s` when > 0, else the fitted
    // period, else `fallback_s`. False (with the reason) when the output failed.
    bool finish(double frame_time_s, double fallback_s, std::string* error = nullptr);
    const BvhExportReport& report() const { return report_; }

  private:
    bool write_row();

    BvhMotionWriter writer_;
    FrameSequence sequence_;
    StreamPeriodFit fit_;
    RotationOrder order_ = kDefaultRotationOrder;
    std::vector<uint8_t> six_;        // per joint: 6 channels
    std::vector<float> row_;          // the last row written
    std::vector<glm::quat> rotation_; // per joint: the last finite rotation
    std::vector<glm::vec3> euler_;    // per joint: the last row's angles (for continuity)
    double position_ = 0;             // the frame's place in its session, for the fit
    bool ok_ = false;
    BvhExportReport report_;
};

} // namespace axis
