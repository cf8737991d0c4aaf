// The relay packets (docs/protocol.md §8): what a stage sends to its viewers over Godot's
// high-level multiplayer, one pose packet per performer per stream frame and a roster on change.
// The one home of the wire constants that the encoders, the decoders and the tests share.
#pragma once

#include "core/protocol/avatar_limit.h"

#include <cstddef>
#include <cstdint>

namespace axis::relay {

// First byte of every relay packet: the kind and, in it, the format version (v1).
constexpr uint8_t kPoseType = 0xA1;
constexpr uint8_t kRosterType = 0xA2;
constexpr uint8_t kFormatVersion = 1;

// Bits per smallest-three component. Chosen by measurement (tests/relay/test_pose_packet.cpp):
// 11 bits reach 0.075 degrees (over the 0.05 budget), 12 bits 0.038 (with the encoder's
// nearest-code search, smallest_three.cpp).
constexpr int kRotationBits = 12;
constexpr int kBitsPerRotation = 2 + 3 * kRotationBits;
// Hips (and reference) positions: signed 24-bit steps of 0.01 cm (0.1 mm), +-838 m.
constexpr float kPositionStepCm = 0.01f;
constexpr int32_t kPositionMax = (1 << 23) - 1;

// Bounds every decoder enforces whatever a peer sends. Roster entries: axis::kMaxAvatars, as
// many as a receiver holds (core/protocol/avatar_limit.h).
static_assert(kMaxAvatars <= 256, "pose packets carry the roster slot in a u8");
constexpr size_t kMaxRosterBytes = 1 << 16; // a roster above this is garbage
constexpr float kMaxOffsetCm = 100000.0f;   // bone offsets above 1 km are garbage
constexpr float kMaxRateHz = 10000.0f;

// Pose packet: type, slot, frame index u32, timecode u32, hips position 3 x i24, the reference
// position when the avatar has one, then the rotations bit-packed (reference first, then joints).
constexpr size_t kPoseHeaderBytes = 1 + 1 + 4 + 4;
constexpr size_t kPositionBytes = 9;

constexpr size_t pose_packet_size(int joints, bool with_ref) {
    const int rotations = joints + (with_ref ? 1 : 0);
    return kPoseHeaderBytes + kPositionBytes * (with_ref ? 2 : 1) +
           (size_t(rotations) * kBitsPerRotation + 7) / 8;
}
constexpr size_t kMaxPosePacketBytes = pose_packet_size(60, true);

} // namespace axis::relay
