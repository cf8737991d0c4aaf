// The one conversion of a core Calc frame (Axis Studio's or Axis Neuron's legacy one) into the
// Dictionary that AxisMocapReceiver.get_calc_frame() and AxisMocapCalcTap.take_frames() return, so
// the newest-value and the lossless paths hand scripts the same keys and types.
#pragma once

#include "core/protocol/calc_frame.h"

#include <godot_cpp/variant/dictionary.hpp>

namespace axis_godot {

// frame_index, mask, and per body part: sensor_quat, bone_quat (Vector4 x, y, z, w), gyro, accel,
// velocity, position (Vector3), lost (int).
godot::Dictionary calc_dictionary(const axis::CalcFrame& frame);
// The same keys but mask; sensor_quat and bone_quat are both the bone's quaternion, lost is 0.
godot::Dictionary calc_dictionary(const axis::LegacyCalcFrame& frame);

} // namespace axis_godot
