// Decoders from framed bytes to plain structs. They never allocate and report problems as text.
#pragma once

#include "bvh_frame.h"
#include "calc_frame.h"
#include "framer.h"

#include <string>

namespace axis {

struct DecodeError {
    std::string message;
};

// Each returns false (and fills `error` when given) for a frame it cannot decode.
bool decode_bvh(const uint8_t* data, size_t size, BvhFrame& out, std::string* error = nullptr);
bool decode_bvh_string(const uint8_t* data, size_t size, BvhFrame& out, std::string* error = nullptr);
bool decode_calc(const uint8_t* data, size_t size, CalcFrame& out, std::string* error = nullptr);
bool decode_calc_legacy(const uint8_t* data, size_t size, LegacyCalcFrame& out, std::string* error = nullptr);

// One decoded frame of any kind; which member is valid follows `kind`.
struct AnyFrame {
    FrameKind kind = FrameKind::Bvh;
    BvhFrame bvh;           // Bvh, BvhString
    CalcFrame calc;         // Calc
    LegacyCalcFrame legacy; // CalcLegacy
    uint32_t avatar_index() const;
    std::string_view avatar_name() const;
    uint32_t frame_index() const; // 0 for string frames
};

bool decode(const RawFrame& raw, AnyFrame& out, std::string* error = nullptr);

} // namespace axis
