// BVH CHANNELS: their names, and a joint's channels in an Axis BVH file, which spell the joint's
// part of the stream's value layout (bvh_layout.h): Xposition Yposition Zposition when the joint
// carries a position, then its three rotations in the rotation order. The take exporter writes
// them, the source pose reads them back, and the simulator reads a generic file's rotation order.
#pragma once

#include "core/protocol/rotation_order.h"

#include <cstdint>
#include <string_view>
#include <vector>

namespace axis {

enum class BvhChannel : uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

const char* channel_name(BvhChannel c);
// Case-insensitive, as BVH writers differ.
bool parse_channel_name(std::string_view text, BvhChannel& out);

// The Axis layout of one joint: 6 channels with a position, 3 without.
std::vector<BvhChannel> axis_joint_channels(bool with_position, RotationOrder order);
// The inverse: false unless `channels` is one of those two layouts.
bool parse_axis_joint_channels(const std::vector<BvhChannel>& channels, bool& with_position,
                               RotationOrder& order);

// The order the joint's rotation channels spell wherever they stand among its channels (generic
// files); false unless there are exactly three and they name three different axes.
bool rotation_channel_order(const std::vector<BvhChannel>& channels, RotationOrder& order);

} // namespace axis
