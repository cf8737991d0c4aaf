#include "terminal_text.h"

#include "core/protocol/utf8.h"

#include <cstdint>
#include <cstdio>

namespace axis::cli {

std::string terminal_safe(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    const auto* s = reinterpret_cast<const unsigned char*>(text.data());
    for (size_t i = 0; i < text.size();) {
        uint32_t cp = 0;
        const size_t len = utf8_sequence(s + i, text.size() - i, &cp);
        const bool control = cp < 0x20 || cp == 0x7F || (cp >= 0x80 && cp < 0xA0);
        if (len == 0 || control || cp == '\\') {
            if (cp == '\\' && len == 1) {
                out += "\\\\";
            } else {
                char hex[8];
                std::snprintf(hex, sizeof hex, "\\x%02X", unsigned(s[i]));
                out += hex;
            }
            i += len == 0 || control ? 1 : len;
            continue;
        }
        out.append(text.data() + i, len);
        i += len;
    }
    return out;
}

} // namespace axis::cli
