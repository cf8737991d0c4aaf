// Frames to CSV for analysis in any tool: one row per frame, a timestamp column, and column
// names in the style of Axis Studio's own export ("Hips-Sensor-Quat-x", "Hips-Joint-Posi-y").
//
// Calc (Axis Studio): Timestamp, Avatar-Index, Avatar-Name, Frame-Index, then per body part the
// fields present in the mask, in Axis Studio's CSV order: Sensor-Lost, Sensor-Quat-x/y/z/w,
// Sensor-Gyro-x/y/z, Sensor-Acce-x/y/z, Joint-Velo-x/y/z, Joint-Posi-x/y/z, Bone-Quat-x/y/z/w.
// Legacy Calc (Axis Neuron): Joint-Posi, Joint-Velo, Bone-Quat-w/x/y/z, Sensor-Acce, Sensor-Gyro.
// BVH: Reference-Xposition... when present, then per bone its BVH channels in wire order
// ("Hips-Xposition", "Hips-Yrotation", ...).
//
// The header follows the first frame; frames of another kind or layout are skipped and counted,
// so a file always has one consistent set of columns.
#pragma once

#include "core/protocol/bone_table.h"
#include "core/protocol/bvh_frame.h"
#include "core/protocol/calc_frame.h"
#include "core/protocol/rotation_order.h"

#include <cstdint>
#include <cstdio>
#include <string>

namespace axis {

class CsvWriter {
  public:
    // Writes to `out` (not owned, not closed).
    explicit CsvWriter(std::FILE* out, SkeletonKind skeleton = SkeletonKind::AxisStudio,
                       RotationOrder order = kDefaultRotationOrder);

    // False (and counted in skipped()) when the frame's layout differs from the first one's.
    bool write(double timestamp_s, const CalcFrame& frame);
    bool write(double timestamp_s, const LegacyCalcFrame& frame);
    bool write(double timestamp_s, const BvhFrame& frame);

    uint64_t rows() const { return rows_; }
    uint64_t skipped() const { return skipped_; }

    // The header line (without newline) for a frame like this one.
    std::string header(const CalcFrame& frame) const;
    std::string header(const LegacyCalcFrame& frame) const;
    std::string header(const BvhFrame& frame) const;

  private:
    bool accept(int kind, uint64_t layout, const std::string& header_line);
    void prefix(double timestamp_s, uint32_t avatar_index, std::string_view name, uint32_t frame_index);
    void value(float v);
    template <typename Part> void part_values(const Part& part, uint32_t mask);

    std::FILE* out_;
    SkeletonKind skeleton_;
    RotationOrder order_;
    int kind_ = -1;
    uint64_t layout_ = 0;
    uint64_t rows_ = 0, skipped_ = 0;
};

} // namespace axis
