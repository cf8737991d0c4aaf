#include "avatar_name.h"

namespace axis {

void AvatarName::assign(std::string_view text) {
    size_t n = text.size();
    if (n > kCapacity) {
        // Cut at a character boundary: never leave half a UTF-8 sequence behind.
        n = kCapacity;
        while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) {
            --n;
        }
    }
    length = static_cast<unsigned char>(n);
    std::memcpy(bytes, text.data(), n);
    std::memset(bytes + n, 0, sizeof bytes - n);
}

void AvatarName::from_wire(const uint8_t* field) {
    const void* nul = std::memchr(field, 0, kCapacity);
    const size_t n = nul ? size_t(static_cast<const uint8_t*>(nul) - field) : kCapacity;
    length = static_cast<unsigned char>(n);
    std::memcpy(bytes, field, kCapacity); // fixed size: two vector moves
    std::memset(bytes + n, 0, sizeof bytes - n);
}

void AvatarName::to_wire(uint8_t* field) const {
    std::memset(field, 0, kCapacity);
    std::memcpy(field, bytes, length);
}

} // namespace axis
