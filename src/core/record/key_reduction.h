// Key reduction with an error bound: drops keys while the curve rebuilt by interpolation (slerp for
// rotations, lerp for positions, as Godot plays them) stays within the bound at every original key.
#pragma once

#include "take.h"

#include <vector>

namespace axis {

struct KeyReductionBounds {
    float rotation_degrees = 0.1f;
    float position_metres = 0.0005f;
};

void reduce_keys(std::vector<RotationKey>& keys, float max_error_degrees);
void reduce_keys(std::vector<PositionKey>& keys, float max_error_metres);
void reduce_keys(Take& take, const KeyReductionBounds& bounds);

// The interpolated value at `time` (clamped to the ends); keys must be non-empty.
glm::quat sample_track(const std::vector<RotationKey>& keys, float time);
glm::vec3 sample_track(const std::vector<PositionKey>& keys, float time);

// Angle between two rotations in degrees (q and -q are the same rotation).
float rotation_angle_degrees(const glm::quat& a, const glm::quat& b);

// How far key m is from the segment a -> b as Godot plays it (slerp / lerp at m's time): degrees
// or metres. The one error rule of reduce_keys and KeyStreamReducer.
float interpolation_error(const RotationKey& a, const RotationKey& b, const RotationKey& m);
float interpolation_error(const PositionKey& a, const PositionKey& b, const PositionKey& m);

} // namespace axis
