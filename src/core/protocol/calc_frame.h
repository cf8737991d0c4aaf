// Decoded calculation ("中间数据") frames: Axis Studio (0xDCCF) and legacy Axis Neuron (0x88FF).
// Fixed size, no heap, like BvhFrame.
#pragma once

#include "avatar_name.h"
#include "version.h"

#include <array>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace axis {

constexpr int kMaxCalcBodyParts = 60;

// Mask bits of byte 54 for category 1 ("PNS"), in wire order inside a block (docs/protocol.md §4.2).
enum CalcField : uint8_t {
    kCalcUnknown01 = 0x01,  // 4 bytes, meaning unknown, kept raw
    kCalcSensorQuat = 0x02, // x, y, z, w
    kCalcGyro = 0x04,
    kCalcAccel = 0x08,
    kCalcVelocity = 0x10,
    kCalcPosition = 0x20,
    kCalcBoneQuat = 0x40, // x, y, z, w
    kCalcLost = 0x80,     // u32
};

// Bytes of one body-part block for a category-1 mask.
int calc_block_size(uint32_t category, uint32_t mask);

struct CalcBodyPart {
    uint32_t unknown01 = 0;
    glm::vec4 sensor_quat{0, 0, 0, 1}; // stored x, y, z, w
    glm::vec3 gyro{0}, accel{0}, velocity{0}, position{0};
    glm::vec4 bone_quat{0, 0, 0, 1}; // x, y, z, w
    uint32_t lost = 0;
};

struct CalcFrame {
    Version version;
    uint32_t data_size = 0; // bytes of body
    uint32_t avatar_index = 0;
    AvatarName avatar_name;
    uint32_t frame_index = 0;
    uint32_t category = 0;
    uint32_t mask = 0; // the whole u32@54; fields are (mask & 0xFF)
    uint32_t reserved = 0;
    int body_count = 0;
    std::array<CalcBodyPart, kMaxCalcBodyParts> parts{};
};

struct LegacyCalcBone {
    glm::vec3 position{0}, velocity{0};
    glm::vec4 quat_wxyz{1, 0, 0, 0}; // stored w, x, y, z on the wire and here
    glm::vec3 accel{0}, gyro{0};

    // The same quaternion as x, y, z, w: the order CalcBodyPart quaternions (and Godot) use.
    glm::vec4 quat_xyzw() const { return {quat_wxyz.y, quat_wxyz.z, quat_wxyz.w, quat_wxyz.x}; }
};

struct LegacyCalcFrame {
    Version version;
    uint32_t data_count = 0; // floats
    uint32_t avatar_index = 0;
    AvatarName avatar_name;
    uint32_t frame_index = 0;
    int bone_count = 0;  // data_count / 16
    int extra_count = 0; // floats after the bones (foot contact flags)
    std::array<LegacyCalcBone, kMaxCalcBodyParts> bones{};
    std::array<float, 15> extra{};
};

} // namespace axis
