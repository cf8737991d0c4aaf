#include "avatar_name.h"

namespace axis {

void AvatarName::assign(std::string_view text) {
    length = static_cast<unsigned char>(text.size() < kCapacity ? text.size() : kCapacity);
    std::memcpy(bytes, text.data(), length);
    std::memset(bytes + length, 0, sizeof bytes - length);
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
