// The one description of the per-body-part fields of Calc frames: wire order, mask bits,
// component counts, JSON keys and Axis Studio's CSV column stems. The decoder, the encoder, the
// CSV writer, the CLI's JSON and the Godot CSV export all walk it with for_each_calc_field, so a
// field is named, sized and ordered in one place (docs/protocol.md §4.1 and §4.2).
#pragma once

#include "byte_io.h"
#include "calc_frame.h"

#include <array>
#include <cstddef>
#include <type_traits>

namespace axis {

struct CalcFieldInfo {
    uint32_t bit;         // mask bit; legacy frames have no mask and always hold every field
    int components;       // 1 = one u32, else that many f32
    const char* axes;     // component names in wire order, for CSV columns ("" for a u32)
    const char* key;      // JSON key of `axis-mocap decode`, also AxisMocapReceiver.get_calc_frame()'s
    const char* csv_stem; // "<Bone>-<stem>-<axis>" in Axis Studio's CSV export; nullptr: not exported
    int csv_rank;         // place in that export's order (Axis Studio puts Sensor-Lost first)
};

// Wire bytes of one field.
constexpr int calc_field_bytes(const CalcFieldInfo& f) {
    return 4 * f.components;
}

// Axis Studio Calc, category 1 ("PNS"): in wire order, bit i = 1 << i.
inline constexpr std::array<CalcFieldInfo, 8> kCalcFields = {{
    {kCalcUnknown01, 1, "", "unknown01", nullptr, -1},
    {kCalcSensorQuat, 4, "xyzw", "sensor_quat", "Sensor-Quat", 1},
    {kCalcGyro, 3, "xyz", "gyro", "Sensor-Gyro", 2},
    {kCalcAccel, 3, "xyz", "accel", "Sensor-Acce", 3},
    {kCalcVelocity, 3, "xyz", "velocity", "Joint-Velo", 4},
    {kCalcPosition, 3, "xyz", "position", "Joint-Posi", 5},
    {kCalcBoneQuat, 4, "xyzw", "bone_quat", "Bone-Quat", 6},
    {kCalcLost, 1, "", "lost", "Sensor-Lost", 0},
}};

// Axis Neuron Calc: 16 floats per bone, every field always present, quaternion w first.
inline constexpr std::array<CalcFieldInfo, 5> kLegacyCalcFields = {{
    {0x01, 3, "xyz", "position", "Joint-Posi", 0},
    {0x02, 3, "xyz", "velocity", "Joint-Velo", 1},
    {0x04, 4, "wxyz", "quat", "Bone-Quat", 2},
    {0x08, 3, "xyz", "accel", "Sensor-Acce", 3},
    {0x10, 3, "xyz", "gyro", "Sensor-Gyro", 4},
}};
inline constexpr uint32_t kLegacyCalcAllFields = 0x1F;

// Byte offset of field i inside a block that holds every field (mask 0xFF; legacy: always).
template <size_t N> constexpr int calc_field_offset(const std::array<CalcFieldInfo, N>& fields, size_t i) {
    int offset = 0;
    for (size_t k = 0; k < i && k < N; ++k) {
        offset += calc_field_bytes(fields[k]);
    }
    return offset;
}

// Bytes of the fields of `fields` selected by `mask`.
template <size_t N>
constexpr int calc_fields_bytes(const std::array<CalcFieldInfo, N>& fields, uint32_t mask) {
    int size = 0;
    for (const CalcFieldInfo& f : fields) {
        size += (mask & f.bit) ? calc_field_bytes(f) : 0;
    }
    return size;
}

namespace detail {

template <typename T> constexpr int calc_member_components() {
    if constexpr (std::is_same_v<T, uint32_t>) {
        return 1;
    } else {
        return int(sizeof(T) / sizeof(float));
    }
}

template <size_t N> constexpr bool calc_fields_well_formed(const std::array<CalcFieldInfo, N>& fields) {
    for (size_t i = 0; i < N; ++i) {
        const CalcFieldInfo& f = fields[i];
        const int axes = int(std::char_traits<char>::length(f.axes));
        if (f.bit != 1u << i || (f.components == 1 ? axes != 0 : axes != f.components)) {
            return false;
        }
        if ((f.csv_stem == nullptr) != (f.csv_rank < 0)) {
            return false;
        }
    }
    return true;
}

static_assert(calc_fields_well_formed(kCalcFields) && calc_fields_well_formed(kLegacyCalcFields),
              "mask bits follow the wire order; axes match the component counts");
static_assert(calc_fields_bytes(kCalcFields, 0xFF) == 88 && calc_fields_bytes(kLegacyCalcFields, 0x1F) == 64,
              "docs/protocol.md §4: 88 bytes per Axis Studio block, 16 floats per Axis Neuron bone");

template <const auto& Fields, size_t I, typename Member, typename Visit>
constexpr void visit_calc_field(Member& member, Visit& visit) {
    static_assert(calc_member_components<std::remove_const_t<Member>>() == Fields[I].components,
                  "the member's type matches the field's component count");
    visit(Fields[I], member);
}

} // namespace detail

// The members behind the table rows, in wire order. Part is CalcBodyPart or LegacyCalcBone, const
// or not; visit(const CalcFieldInfo&, member&) gets a uint32_t, glm::vec3 or glm::vec4.
template <typename Part, typename Visit> constexpr void for_each_calc_field(Part& p, Visit&& visit) {
    using detail::visit_calc_field;
    if constexpr (std::is_same_v<std::remove_const_t<Part>, CalcBodyPart>) {
        visit_calc_field<kCalcFields, 0>(p.unknown01, visit);
        visit_calc_field<kCalcFields, 1>(p.sensor_quat, visit);
        visit_calc_field<kCalcFields, 2>(p.gyro, visit);
        visit_calc_field<kCalcFields, 3>(p.accel, visit);
        visit_calc_field<kCalcFields, 4>(p.velocity, visit);
        visit_calc_field<kCalcFields, 5>(p.position, visit);
        visit_calc_field<kCalcFields, 6>(p.bone_quat, visit);
        visit_calc_field<kCalcFields, 7>(p.lost, visit);
    } else {
        static_assert(std::is_same_v<std::remove_const_t<Part>, LegacyCalcBone>, "a Calc body part");
        visit_calc_field<kLegacyCalcFields, 0>(p.position, visit);
        visit_calc_field<kLegacyCalcFields, 1>(p.velocity, visit);
        visit_calc_field<kLegacyCalcFields, 2>(p.quat_wxyz, visit);
        visit_calc_field<kLegacyCalcFields, 3>(p.accel, visit);
        visit_calc_field<kLegacyCalcFields, 4>(p.gyro, visit);
    }
}

// The fields selected by `mask` that Axis Studio's CSV export has, in its column order.
template <typename Part, typename Visit>
constexpr void for_each_csv_field(Part& p, uint32_t mask, Visit&& visit) {
    for (int rank = 0; rank < 8; ++rank) {
        for_each_calc_field(p, [&](const CalcFieldInfo& f, auto& member) {
            if (f.csv_rank == rank && (mask & f.bit)) {
                visit(f, member);
            }
        });
    }
}

// True when CalcBodyPart's members sit exactly like a 0xFF-mask block on the wire (a little-endian
// host, no padding), so the decoder may copy whole blocks.
inline bool calc_body_part_is_wire_layout() {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    static const bool matches = [] {
        const CalcBodyPart part;
        const auto* base = reinterpret_cast<const uint8_t*>(&part);
        bool same = sizeof(CalcBodyPart) == size_t(calc_fields_bytes(kCalcFields, 0xFF));
        size_t i = 0;
        for_each_calc_field(part, [&](const CalcFieldInfo&, const auto& member) {
            same = same &&
                   reinterpret_cast<const uint8_t*>(&member) - base == calc_field_offset(kCalcFields, i++);
        });
        return same;
    }();
    return matches;
#else
    return false;
#endif
}

// Field values on the wire: little-endian u32 or f32 components. Each returns the position after
// the value.
inline const uint8_t* load_calc_value(const uint8_t* q, uint32_t& v) {
    v = wire::u32(q);
    return q + 4;
}
template <glm::length_t N> const uint8_t* load_calc_value(const uint8_t* q, glm::vec<N, float>& v) {
    for (glm::length_t i = 0; i < N; ++i, q += 4) {
        v[i] = wire::f32(q);
    }
    return q;
}
inline uint8_t* store_calc_value(uint8_t* q, uint32_t v) {
    wire::put_u32(q, v);
    return q + 4;
}
template <glm::length_t N> uint8_t* store_calc_value(uint8_t* q, const glm::vec<N, float>& v) {
    for (glm::length_t i = 0; i < N; ++i, q += 4) {
        wire::put_f32(q, v[i]);
    }
    return q;
}

} // namespace axis
