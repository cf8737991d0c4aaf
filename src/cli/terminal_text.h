// Text that came from a peer (avatar names, ...) made safe to print on a terminal, so a name
// cannot move the cursor, retitle the window or hide other output.
#pragma once

#include <string>
#include <string_view>

namespace axis::cli {

// Valid UTF-8 printable text unchanged; control characters (C0, DEL, C1), invalid UTF-8 bytes and
// backslashes as \xNN escapes (\\ for a backslash).
std::string terminal_safe(std::string_view text);

} // namespace axis::cli
