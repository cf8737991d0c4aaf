// The Calc field table (calc_fields.h) against the wire layout written out in docs/protocol.md §4:
// if a row's size, order or member drifts, the decoder, encoder, CSV and JSON would all follow it
// silently, so this spells the layout out independently of the table.
#include "protocol/protocol_fixtures.h"

#include "core/protocol/byte_io.h"
#include "core/protocol/calc_fields.h"

#include <doctest/doctest.h>

#include <cstring>
#include <iterator>
#include <type_traits>
#include <vector>

using namespace axis;
using namespace axis::test;

namespace {

// docs/protocol.md §4.2 (category 1) and §4.1: 32-bit words per field, in wire order.
struct DocField {
    uint32_t bit;
    int words;
    const char* key;
};
const DocField kDocCalc[] = {{0x01, 1, "unknown01"}, {0x02, 4, "sensor_quat"}, {0x04, 3, "gyro"},
                             {0x08, 3, "accel"},     {0x10, 3, "velocity"},    {0x20, 3, "position"},
                             {0x40, 4, "bone_quat"}, {0x80, 1, "lost"}};
const DocField kDocLegacy[] = {
    {0x01, 3, "position"}, {0x02, 3, "velocity"}, {0x04, 4, "quat"}, {0x08, 3, "accel"}, {0x10, 3, "gyro"}};

// Every component of a part as 32-bit words, in the table's order, for the fields of `mask`.
template <typename Part> std::vector<uint32_t> words_of(const Part& part, uint32_t mask) {
    std::vector<uint32_t> out;
    for_each_calc_field(part, [&](const CalcFieldInfo& f, const auto& v) {
        if (!(mask & f.bit)) {
            return;
        }
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, uint32_t>) {
            out.push_back(v);
        } else {
            for (int i = 0; i < v.length(); ++i) {
                uint32_t bits;
                std::memcpy(&bits, &v[i], 4);
                out.push_back(bits);
            }
        }
    });
    return out;
}

template <glm::length_t N> std::vector<uint32_t> float_bits(const glm::vec<N, float>& v) {
    std::vector<uint32_t> out(static_cast<size_t>(N));
    std::memcpy(out.data(), &v[0], 4 * size_t(N));
    return out;
}

// A category-1 block for `mask` whose word k (counted over the whole 0xFF block) is 1000 + k,
// written from the docs' sizes, not from the table.
Bytes doc_block(uint32_t mask) {
    Bytes body;
    int word = 0;
    for (const DocField& d : kDocCalc) {
        for (int i = 0; i < d.words; ++i, ++word) {
            if (mask & d.bit) {
                const uint32_t v = 1000u + uint32_t(word);
                for (int b = 0; b < 4; ++b) {
                    body.push_back(uint8_t(v >> (8 * b)));
                }
            }
        }
    }
    return body;
}

} // namespace

TEST_CASE("calc field table: sizes, offsets, bits and keys follow docs/protocol.md") {
    REQUIRE(kCalcFields.size() == std::size(kDocCalc));
    int offset = 0;
    for (size_t i = 0; i < kCalcFields.size(); ++i) {
        CAPTURE(i);
        CHECK(kCalcFields[i].bit == kDocCalc[i].bit);
        CHECK(calc_field_bytes(kCalcFields[i]) == 4 * kDocCalc[i].words);
        CHECK(calc_field_offset(kCalcFields, i) == offset);
        CHECK(std::string_view(kCalcFields[i].key) == kDocCalc[i].key);
        CHECK(calc_block_size(1, kDocCalc[i].bit) == 4 * kDocCalc[i].words);
        offset += 4 * kDocCalc[i].words;
    }
    CHECK(offset == 88);
    CHECK(calc_block_size(1, 0xFF) == 88);
    CHECK(calc_block_size(1, 0xFE) == 84);

    REQUIRE(kLegacyCalcFields.size() == std::size(kDocLegacy));
    offset = 0;
    for (size_t i = 0; i < kLegacyCalcFields.size(); ++i) {
        CAPTURE(i);
        CHECK(calc_field_bytes(kLegacyCalcFields[i]) == 4 * kDocLegacy[i].words);
        CHECK(calc_field_offset(kLegacyCalcFields, i) == offset);
        CHECK(std::string_view(kLegacyCalcFields[i].key) == kDocLegacy[i].key);
        offset += 4 * kDocLegacy[i].words;
    }
    CHECK(offset == 16 * 4);
    CHECK(calc_fields_bytes(kLegacyCalcFields, kLegacyCalcAllFields) == 16 * 4);
}

TEST_CASE("calc field table: the members it names hold the words the docs place there") {
    // Decoding a block built from the docs puts word k into the k-th component the table visits,
    // for the full block (the decoder's copy path) and for masks that take the field-by-field path.
    for (uint32_t mask : {0xFFu, 0xFEu, 0x7Fu, 0x81u, 0x42u, 0x3Cu, 0x80u}) {
        CAPTURE(mask);
        const Bytes block = doc_block(mask);
        CalcFrame header = make_calc(mask, 0);
        Bytes b;
        encode_calc(header, b);
        b.insert(b.end(), block.begin(), block.end());
        wire::put_u32(b.data() + 6, uint32_t(block.size()));
        CalcFrame c;
        std::string err;
        REQUIRE_MESSAGE(decode_calc(b.data(), b.size(), c, &err), err);
        REQUIRE(c.body_count == 1);
        std::vector<uint32_t> expected;
        int word = 0;
        for (const DocField& d : kDocCalc) {
            for (int i = 0; i < d.words; ++i, ++word) {
                if (mask & d.bit) {
                    expected.push_back(1000u + uint32_t(word));
                }
            }
        }
        CHECK(words_of(c.parts[0], mask) == expected);
        // The member behind each row by name, against the docs' word positions.
        const CalcBodyPart& p = c.parts[0];
        auto holds = [mask](uint32_t bit, const std::vector<uint32_t>& got, uint32_t first) {
            for (size_t i = 0; i < got.size(); ++i) {
                if (got[i] != (mask & bit ? first + uint32_t(i) : got[i])) {
                    return false;
                }
            }
            return true;
        };
        CHECK(holds(0x01, {p.unknown01}, 1000));
        CHECK(holds(0x02, float_bits(p.sensor_quat), 1001));
        CHECK(holds(0x04, float_bits(p.gyro), 1005));
        CHECK(holds(0x08, float_bits(p.accel), 1008));
        CHECK(holds(0x10, float_bits(p.velocity), 1011));
        CHECK(holds(0x20, float_bits(p.position), 1014));
        CHECK(holds(0x40, float_bits(p.bone_quat), 1017));
        CHECK(holds(0x80, {p.lost}, 1021));
        // And the encoder writes those words back in the same places.
        Bytes again;
        encode_calc(c, again);
        CHECK(Bytes(again.begin() + 64, again.end()) == block);
    }
}

TEST_CASE("calc field table: CalcBodyPart mirrors a full block, so the decoder may copy it") {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    CHECK(calc_body_part_is_wire_layout());
#endif
    // Legacy bones: word k of the 16 is the k-th component visited (quaternion w first).
    LegacyCalcFrame legacy = make_legacy_calc(1, 0);
    Bytes b;
    encode_calc_legacy(legacy, b);
    REQUIRE(b.size() == 64 + 64);
    for (uint32_t k = 0; k < 16; ++k) {
        wire::put_u32(b.data() + 64 + 4 * k, 2000u + k);
    }
    LegacyCalcFrame decoded;
    REQUIRE(decode_calc_legacy(b.data(), b.size(), decoded));
    std::vector<uint32_t> expected;
    for (uint32_t k = 0; k < 16; ++k) {
        expected.push_back(2000u + k);
    }
    CHECK(words_of(decoded.bones[0], kLegacyCalcAllFields) == expected);
    const LegacyCalcBone& bone = decoded.bones[0];
    CHECK(float_bits(bone.position) == std::vector<uint32_t>{2000, 2001, 2002});
    CHECK(float_bits(bone.velocity) == std::vector<uint32_t>{2003, 2004, 2005});
    CHECK(float_bits(bone.quat_wxyz) == std::vector<uint32_t>{2006, 2007, 2008, 2009});
    CHECK(float_bits(bone.accel) == std::vector<uint32_t>{2010, 2011, 2012});
    CHECK(float_bits(bone.gyro) == std::vector<uint32_t>{2013, 2014, 2015});
}

TEST_CASE("calc field table: CSV columns follow Axis Studio's export order") {
    std::vector<std::string> stems;
    const CalcBodyPart part;
    for_each_csv_field(part, 0xFF, [&](const CalcFieldInfo& f, const auto&) { stems.push_back(f.csv_stem); });
    CHECK(stems == std::vector<std::string>{"Sensor-Lost", "Sensor-Quat", "Sensor-Gyro", "Sensor-Acce",
                                            "Joint-Velo", "Joint-Posi", "Bone-Quat"});
    stems.clear();
    for_each_csv_field(part, 0x7E, [&](const CalcFieldInfo& f, const auto&) { stems.push_back(f.csv_stem); });
    CHECK(stems.size() == 6); // no Sensor-Lost without bit 0x80; unknown01 is never exported
    CHECK(stems.front() == "Sensor-Quat");
}
