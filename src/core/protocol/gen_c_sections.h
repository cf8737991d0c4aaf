// The trailing sections of generation C BVH frames (protocol.md §2.4, §2.4.1): rigid bodies
// (props) and foot grounding. Fixed size, so a BvhFrame that carries them still never allocates;
// more records than are kept are counted (the *_total fields) but not stored.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace axis {

constexpr size_t kRigidBodyRecordSize = 44;
constexpr size_t kGroundablePointRecordSize = 128;
constexpr size_t kKeptRigidBodies = 16;
constexpr size_t kKeptGroundablePoints = 4;
constexpr uint32_t kNoStudioBone = 0xFFFFFFFFu;

struct RigidBody {
    int32_t id = 0;                       // key, per avatar
    uint32_t unknown4 = 0;                // bytes 4..7: not read by Noitom's SDK, meaning unknown
    uint32_t studio_bone = kNoStudioBone; // attached joint as a "studio bone id", or none
    int32_t status = 0;                   // raw; values unknown
    glm::vec3 position{0};                // as on the wire (cm, Axis space, inferred)
    glm::quat rotation{1, 0, 0, 0};       // wire order x, y, z, w; not normalised
};

struct GroundablePoint {
    uint32_t studio_bone = 0;
    uint32_t lowest_index = 0;
    std::array<float, 30> values{}; // raw; meaning unknown
};

struct GenCSections {
    uint32_t rigid_total = 0; // count on the wire
    uint32_t rigid_count = 0; // kept, <= kKeptRigidBodies
    std::array<RigidBody, kKeptRigidBodies> rigid{};
    bool has_grounding = false; // the frame carried the grounding sections
    uint32_t point_total = 0, point_count = 0;
    std::array<GroundablePoint, kKeptGroundablePoints> points{};
    uint32_t grounded_total = 0;             // grounding-bone entries on the wire
    std::array<uint64_t, 4> grounded_bits{}; // studio bone ids 0..255 listed as grounded
    bool damaged = false;                    // the counts do not fit the frame: nothing kept

    void clear() { *this = GenCSections{}; }
    bool grounded(uint32_t studio_bone) const {
        return studio_bone < 256 && (grounded_bits[studio_bone >> 6] >> (studio_bone & 63) & 1);
    }
};

// Reads the sections from p[offset, size) of a generation C frame. `grounding` says whether the
// frame announces them (version >= 2.1.0.4 and bit 30 of u32@58). Counts that overrun the frame
// leave out.damaged set and nothing kept; returns !damaged.
bool decode_gen_c_sections(const uint8_t* p, size_t size, size_t offset, bool grounding, GenCSections& out);
// Appends the sections (the kept records; the counts written are the kept counts).
void encode_gen_c_sections(const GenCSections& sections, bool grounding, std::vector<uint8_t>& out);
// Bytes the sections take, from their counts.
size_t gen_c_sections_size(const GenCSections& sections, bool grounding);

// The Axis Studio BVH joint (bone_table(SkeletonKind::AxisStudio) index) of a studio bone id,
// or -1 (unknown id, an end site, or Spine3 which that skeleton lacks).
int studio_bone_joint(uint32_t studio_bone);

} // namespace axis
