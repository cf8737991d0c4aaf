// The relay roster (docs/protocol.md §8.2): what a viewer needs to rebuild the stage's frames from
// pose packets. Sent reliably on every change and to each peer that joins. Fixed size: decoding
// into an existing Roster never allocates.
#pragma once

#include "core/protocol/avatar_name.h"
#include "core/protocol/bone_table.h"
#include "core/protocol/bvh_frame.h"
#include "core/protocol/rotation_order.h"
#include "core/protocol/version.h"
#include "relay_format.h"

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace axis::relay {

// One performer; its slot (the index in Roster::entries) is what its pose packets carry.
struct RosterEntry {
    uint32_t avatar_index = 0;
    AvatarName name;
    Version version;
    bool with_disp = false;
    bool with_ref = false;
    uint32_t raw50 = 0;
    // With displacement: each joint's constant offset from its parent (cm, Axis space); [0] unused.
    std::array<glm::vec3, kBoneCount> offsets{};
};

struct Roster {
    SkeletonKind kind = SkeletonKind::AxisStudio;
    RotationOrder order = kDefaultRotationOrder; // the stage's channel order (informative)
    float rate_hz = 0;                           // stream rate, 0 when unknown
    int count = 0;
    std::array<RosterEntry, kMaxAvatars> entries{};

    // The slot of that avatar, or -1.
    int find(uint32_t avatar_index) const;
};

// Whether the stage can relay this frame: a binary or string BVH frame of the 59-joint layouts.
bool relayable(const BvhFrame& frame);
// The entry a frame describes (its offsets when it carries displacement).
void entry_from_frame(const BvhFrame& frame, RosterEntry& out);
// Whether `frame` still matches `entry` (name, version, layout, offsets within 0.001 cm).
bool entry_matches(const RosterEntry& entry, const BvhFrame& frame);

// Replaces `out` with the encoded roster.
void encode_roster(const Roster& roster, std::vector<uint8_t>& out);
// False (with the reason) for anything an encoder does not write: another type or version,
// counts, lengths, flags, kinds or orders out of range, non-finite or huge values, duplicate
// avatars, bytes missing or left over. `out` is unspecified then.
bool decode_roster(const uint8_t* data, size_t size, Roster& out, std::string* error = nullptr);

} // namespace axis::relay
