#include "version.h"

#include <cstdio>

namespace axis {

Version Version::from_wire(const uint8_t* b) {
    return Version{b[3], b[2], b[1], b[0]};
}

void Version::to_wire(uint8_t* b) const {
    b[0] = build;
    b[1] = revision;
    b[2] = minor;
    b[3] = major;
}

std::string Version::to_string() const {
    char text[20];
    std::snprintf(text, sizeof text, "%u.%u.%u.%u", major, minor, revision, build);
    return text;
}

} // namespace axis
