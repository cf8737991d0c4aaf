// One decoded BVH frame (binary generations A/B/C, or a string frame). Fixed size: decoding into
// an existing BvhFrame never allocates, so the network thread can reuse one per avatar.
#pragma once

#include "avatar_name.h"
#include "bvh_layout.h"
#include "frame_kind.h"
#include "gen_c_sections.h"
#include "rotation_order.h"
#include "timecode.h"
#include "version.h"

#include <array>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <optional>

namespace axis {

enum class HeaderGeneration : uint8_t { A, B, C, None /* string frames */ };

// 60 joints with displacement plus a 6-value reference node: anything larger is not a BVH frame.
constexpr int kMaxBvhValues = 6 * 60 + 6;

struct BvhFrame {
    FrameKind kind = FrameKind::Bvh;
    HeaderGeneration generation = HeaderGeneration::B;
    Version version;
    uint16_t data_count = 0;
    bool with_disp = false;
    bool with_ref = false;
    uint32_t avatar_index = 0;
    AvatarName avatar_name;
    uint32_t frame_index = 0;
    uint32_t raw50 = 0, raw54 = 0, raw58 = 0;
    std::optional<Timecode> timecode; // from raw54; absent when 0
    std::array<float, kMaxBvhValues> values{};
    GenCSections gen_c; // generation C only: rigid bodies (props) and grounding; empty otherwise

    // The value layout these flags select (180/186/354/360 values, docs/protocol.md §2.5).
    BvhLayout layout() const { return {with_disp, with_ref}; }
    // Per-bone accessors over that layout. Bones are 0..joint_count()-1 in the order of bone_table().
    int joint_count() const;
    bool has_position(int bone) const;  // Hips always; others only with_disp
    glm::vec3 position(int bone) const; // cm, Axis space; zero when absent
    glm::vec3 euler(int bone) const;    // the raw three rotation channels, degrees
    glm::quat rotation(int bone, RotationOrder order = kDefaultRotationOrder) const;
    // rotation() of bones 0..count-1 into out[], identity past joint_count(). One pass, no
    // per-bone bounds checks: the fast path for a whole skeleton.
    void rotations(glm::quat* out, int count, RotationOrder order = kDefaultRotationOrder) const;
    // The reference node (6 values before Hips) when with_ref.
    glm::vec3 reference_position() const;
    glm::vec3 reference_euler() const;

    // Offset of a bone's first channel in values[] (position when present, else rotation).
    int value_offset(int bone) const;
};

} // namespace axis
