// The 32-byte UTF-8 avatar name field, NUL-padded or filling all 32 bytes. Fixed size: no heap.
#pragma once

#include <cstdint>
#include <cstring>
#include <string_view>

namespace axis {

struct AvatarName {
    static constexpr size_t kCapacity = 32;
    char bytes[kCapacity + 1] = {}; // always NUL-terminated
    unsigned char length = 0;

    void assign(std::string_view text); // truncates to 32 bytes, at a UTF-8 character boundary
    void from_wire(const uint8_t* field32);
    void to_wire(uint8_t* field32) const;
    std::string_view view() const { return {bytes, length}; }
    friend bool operator==(const AvatarName& a, const AvatarName& b) { return a.view() == b.view(); }
};

} // namespace axis
