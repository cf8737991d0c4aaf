// JSON rendering of decoded frames: the exact contract of `axis-mocap decode` (docs/cli.md).
// Other commands that print frames reuse it so every tool speaks the same format.
#pragma once

#include "core/protocol/decoder.h"

#include <string>
#include <string_view>

namespace axis::cli {

// Appends one JSON object for `frame`, without a trailing newline.
void append_frame_json(const AnyFrame& frame, std::string& out);

// A JSON string literal. Invalid UTF-8 bytes become U+FFFD so the output is always valid JSON.
void append_json_string(std::string_view text, std::string& out);

// %.9g, enough for any float32 to read back bit for bit; NaN and infinities (not JSON) as null.
void append_json_float(float value, std::string& out);

} // namespace axis::cli
