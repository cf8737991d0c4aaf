// Encoders: the inverse of the decoders, used by the simulator and the tests to build real bytes.
// They append to `out` (reuse its capacity to stay allocation-free).
#pragma once

#include "bvh_frame.h"
#include "calc_frame.h"

#include <vector>

namespace axis {

// Writes frame.generation's header layout (A, B or C; C with zero trailing sections).
void encode_bvh(const BvhFrame& frame, std::vector<uint8_t>& out);
// "<index> <name> v0 ... vN ||\r\n" with %.9g values (crlf optional).
void encode_bvh_string(const BvhFrame& frame, std::vector<uint8_t>& out, bool crlf = true);
void encode_calc(const CalcFrame& frame, std::vector<uint8_t>& out);
void encode_calc_legacy(const LegacyCalcFrame& frame, std::vector<uint8_t>& out);

// The DataCount of `joints` joints in that layout (BvhLayout::value_count). For building frames.
int bvh_value_count(int joints, bool with_disp, bool with_ref);

} // namespace axis
