// DATA_VER: four bytes on the wire, b2 b3 b4 b5 = build, revision, minor, major (docs/protocol.md §2.1).
#pragma once

#include <cstdint>
#include <string>

namespace axis {

struct Version {
    uint8_t major = 0, minor = 0, revision = 0, build = 0;

    static Version from_wire(const uint8_t* four_bytes);
    void to_wire(uint8_t* four_bytes) const;
    uint32_t packed() const {
        return uint32_t(major) << 24 | uint32_t(minor) << 16 | uint32_t(revision) << 8 | build;
    }
    std::string to_string() const; // "major.minor.revision.build"

    friend bool operator<(const Version& a, const Version& b) { return a.packed() < b.packed(); }
    friend bool operator>=(const Version& a, const Version& b) { return !(a < b); }
    friend bool operator==(const Version& a, const Version& b) { return a.packed() == b.packed(); }
    friend bool operator!=(const Version& a, const Version& b) { return !(a == b); }
};

constexpr Version kVersionGenA{1, 0, 0, 3};       // old Axis Neuron header layout
constexpr Version kVersionAxisNeuron{1, 1, 0, 0}; // generation B
constexpr Version kVersionAxisStudio{1, 1, 0, 1}; // generation B, as Axis Studio sends it
constexpr Version kVersionGenC{2, 0, 0, 0};       // trailing rigid-body sections
constexpr Version kVersionGenCGrounding{2, 1, 0, 4};

} // namespace axis
