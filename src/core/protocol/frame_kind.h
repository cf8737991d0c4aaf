#pragma once

#include <cstdint>
#include <string_view>

namespace axis {

enum class FrameKind : uint8_t {
    Bvh,        // 0xDDFF ... 0xEEFF binary BVH, generations A, B and C
    BvhString,  // "<index> <name> v0 ... vN ||"
    Calc,       // 0xDCCF ... 0xECCF Axis Studio calculation data
    CalcLegacy, // 0x88FF ... 0x99FF Axis Neuron calculation data
};

// "bvh", "bvh_string", "calc", "calc_legacy": the names of the CLI's JSON contract.
std::string_view to_string(FrameKind kind);

// Wire tokens (little-endian u16 at offset 0 and 62).
constexpr uint16_t kBvhToken1 = 0xDDFF;
constexpr uint16_t kBvhToken2 = 0xEEFF;
constexpr uint16_t kCalcToken1 = 0xDCCF;
constexpr uint16_t kCalcToken2 = 0xECCF;
constexpr uint16_t kLegacyCalcToken1 = 0x88FF;
constexpr uint16_t kLegacyCalcToken2 = 0x99FF;
constexpr uint16_t kCommandToken1 = 0xAAFF;
constexpr uint16_t kCommandToken2 = 0xBBFF;
// Remote-control messages (protocol.md section 14): 0xD4DF, 0x004A, u32 N, N bytes of JSON, 0xE4DF.
constexpr uint16_t kRemoteToken1 = 0xD4DF;
constexpr uint16_t kRemoteToken2 = 0xE4DF;
constexpr uint16_t kRemoteType = 0x004A;

// First bytes (low byte of the LE token) of every binary packet the framer knows.
constexpr bool is_binary_token_start(uint8_t c) {
    return c == 0xFF || c == 0xCF || c == 0xDF;
}

constexpr size_t kHeaderSize = 64;

} // namespace axis
