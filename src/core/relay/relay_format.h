// The relay packets (docs/protocol.md §8): what a stage sends to its viewers over Godot's
// high-level multiplayer: pose packets (one per performer per stream frame, several to a datagram)
// and a roster on change.
// The one home of the wire constants that the encoders, the decoders and the tests share.
#pragma once

#include "core/protocol/avatar_limit.h"

#include <cstddef>
#include <cstdint>

#include "core/protocol/bone_table.h"
#include "smallest_three.h"

namespace axis::relay {

// First byte of every relay packet: the kind and, with it, the format version (2). The roster
// carries the version in its second byte; the pose type changes with the version (format 1's
// was 0xA1), so a viewer of another format counts a stage's pose packets as malformed.
constexpr uint8_t kPoseType = 0xA3;
constexpr uint8_t kRosterType = 0xA2;
constexpr uint8_t kFormatVersion = 2;

// Bits per rotation, a mixed-radix smallest-three code (smallest_three.h) of kRotationLevels
// levels per component. Chosen by measurement (tests/relay/test_pose_packet.cpp, 418,000
// rotations with 100,000 where the error peaks, with the encoder's nearest-code search): 37 bits
// (3,250 levels) reach 0.0491 degrees, 36 bits (2,580) 0.0620, over the 0.05 budget. Format 1's
// 38 bits (4,096 levels, 12 bits a component) reached 0.0392 but made a 300-byte packet that
// ENet's headers took to 311 bytes on the wire.
constexpr int kBitsPerRotation = 37;
constexpr uint32_t kRotationLevels = smallest_three_levels(kBitsPerRotation);
static_assert(kRotationLevels == 3250, "docs/protocol.md §8.1 names the levels");
// Hips (and reference) positions: signed 24-bit steps of 0.01 cm (0.1 mm), +-838 m.
constexpr float kPositionStepCm = 0.01f;
constexpr int32_t kPositionMax = (1 << 23) - 1;

// Bounds every decoder enforces whatever a peer sends. Roster entries: axis::kMaxAvatars, as
// many as a receiver holds (core/protocol/avatar_limit.h).
constexpr size_t kMaxRosterBytes = 1 << 16; // a roster above this is garbage
constexpr float kMaxOffsetCm = 100000.0f;   // bone offsets above 1 km are garbage
constexpr float kMaxRateHz = 10000.0f;

// Pose packet: type, slot (bit 7: a reference node), frame index u32, timecode u32, hips position
// 3 x i24, the reference position when the avatar has one, then the rotations bit-packed
// (reference first, then joints). Byte 1 gives the packet's size, so packets sit back to back in
// a datagram without lengths.
constexpr size_t kPoseHeaderBytes = 1 + 1 + 4 + 4;
constexpr size_t kPositionBytes = 9;
constexpr uint8_t kSlotMask = 0x3f;
constexpr uint8_t kSlotWithRef = 0x80;
static_assert(kMaxAvatars - 1 <= kSlotMask, "every slot fits beside the reference flag");

constexpr size_t pose_packet_size(int joints, bool with_ref) {
    const int rotations = joints + (with_ref ? 1 : 0);
    return kPoseHeaderBytes + kPositionBytes * (with_ref ? 2 : 1) +
           (size_t(rotations) * kBitsPerRotation + 7) / 8;
}
constexpr size_t kMaxPosePacketBytes = pose_packet_size(60, true);

// Pose datagram: as many pose packets back to back as fit one ENet datagram unfragmented, so its
// per-command header (8 bytes) and SceneMultiplayer's 1-byte prefix are paid once per datagram,
// not per performer: ENet's 1,350-byte MTU minus its datagram header (4), an optional checksum
// (4), the largest command header it reserves before fragmenting (24, a fragment's) and the
// prefix (1). Four 292-byte packets (1,168 bytes) fit; five would not.
constexpr size_t kEnetMtu = 1350;
constexpr size_t kMaxPoseDatagramBytes = kEnetMtu - 4 - 4 - 24 - 1;
static_assert(kMaxPoseDatagramBytes >= kMaxPosePacketBytes, "a datagram holds one packet at least");
constexpr size_t kMaxPosePacketsPerDatagram = kMaxPoseDatagramBytes / pose_packet_size(kBoneCount, false);

} // namespace axis::relay
