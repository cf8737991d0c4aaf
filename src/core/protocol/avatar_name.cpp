#include "avatar_name.h"

namespace axis {

void AvatarName::assign(std::string_view text) {
    length = static_cast<unsigned char>(text.size() < kCapacity ? text.size() : kCapacity);
    std::memcpy(bytes, text.data(), length);
    std::memset(bytes + length, 0, sizeof bytes - length);
}

void AvatarName::from_wire(const uint8_t* field) {
    size_t n = 0;
    while (n < kCapacity && field[n] != 0) {
        ++n;
    }
    assign(std::string_view(reinterpret_cast<const char*>(field), n));
}

void AvatarName::to_wire(uint8_t* field) const {
    std::memset(field, 0, kCapacity);
    std::memcpy(field, bytes, length);
}

} // namespace axis
