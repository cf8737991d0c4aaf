// The relay pose packet (docs/protocol.md §8.1): one performer's stream frame in 292 bytes
// instead of 1,508. Decoding gives back the BvhFrame the socket path produces, so a viewer's frame
// enters the receiver's pipeline like any other.
#pragma once

#include "core/protocol/bvh_frame.h"
#include "relay_format.h"
#include "relay_roster.h"

#include <cstdint>
#include <string>

namespace axis::relay {

// Writes the pose packet of a relayable() frame into `out` (kMaxPosePacketBytes at least) and
// returns its size. `order` is the channel order the frame's Euler angles are in. Positions
// beyond the packet's range (+-838 m) are clamped and `clamped` set when given.
size_t encode_pose_packet(const BvhFrame& frame, uint8_t slot, RotationOrder order, uint8_t* out,
                          bool* clamped = nullptr);

// The slot a pose packet names (the roster entry to decode it with); -1 when it is no pose packet.
int pose_packet_slot(const uint8_t* data, size_t size);
// The size the pose packet at the start of `data` has by its own header (byte 1's reference flag),
// which splits a datagram of packets back to back; 0 when `data` starts no pose packet.
size_t pose_packet_claimed_size(const uint8_t* data, size_t size);

// Rebuilds the frame from a pose packet and its roster entry: a generation B binary frame with
// the entry's layout, version and offsets, its Euler angles in `order`. False (with the reason)
// for a size that does not match the entry, or a rotation no encoder writes.
bool decode_pose_packet(const uint8_t* data, size_t size, const RosterEntry& entry, RotationOrder order,
                        BvhFrame& out, std::string* error = nullptr);

} // namespace axis::relay
