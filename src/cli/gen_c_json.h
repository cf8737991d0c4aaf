// JSON of the generation C sections (rigid bodies, grounding) for `decode` and the other
// frame printers (docs/cli.md describes the keys).
#pragma once

#include "core/protocol/gen_c_sections.h"

#include <string>

namespace axis::cli {

// Appends ,"rigid_bodies":[...] and, when present, ,"grounding":{...} (or
// ,"sections_damaged":true) to an open JSON object.
void append_gen_c_json(const GenCSections& sections, std::string& out);

} // namespace axis::cli
