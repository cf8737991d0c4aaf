// Axis Studio Calc (0xDCCF) with any mask subset, the seed's numbers, and legacy Calc (0x88FF).
#include "protocol/protocol_fixtures.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>

using namespace axis;
using namespace axis::test;

TEST_CASE("seed calc frame: header and Hips sensor quaternion x = 0.029072560369968414") {
    Bytes b = seed_calc_frame();
    REQUIRE(b.size() == 64 + 4956);
    CalcFrame c;
    std::string err;
    REQUIRE(decode_calc(b.data(), b.size(), c, &err));
    CHECK(c.version.to_string() == "2.0.0.0");
    CHECK(c.data_size == 4956);
    CHECK(c.frame_index == 6);
    CHECK(c.category == 1);
    CHECK(c.mask == 0xFE);
    CHECK(calc_block_size(1, 0xFE) == 84);
    CHECK(c.body_count == 59);
    CHECK(c.avatar_name.view() == "chr00");
    CHECK(double(c.parts[0].sensor_quat.x) == 0.029072560369968414);
    // Word 20 of every block is the lost flag, as a u32.
    CHECK(c.parts[0].lost == 0);
    CHECK(c.parts[1].lost == 1);
    CHECK(c.parts[58].lost == 0);
    // Bone quaternion = words 16..19 of the block.
    CHECK(c.parts[0].bone_quat.x == float(16 % 97) / 97.0f);
    CHECK(c.parts[0].bone_quat.w == float(19 % 97) / 97.0f);
    CHECK(c.parts[2].position.z == float((2 * 21 + 15) % 97) / 97.0f);
}

TEST_CASE("calc block sizes and every mask subset round-trip") {
    CHECK(calc_block_size(1, 0) == 0);
    CHECK(calc_block_size(1, 0xFF) == 88);
    CHECK(calc_block_size(1, 0x80) == 4);
    CHECK(calc_block_size(1, 0x42) == 32);
    CHECK(calc_block_size(3, 0xFE) == 0);
    for (uint32_t mask = 1; mask < 256; ++mask) {
        CAPTURE(mask);
        CalcFrame src = make_calc(mask, 59, 1, "演员一", mask, mask);
        Bytes b;
        encode_calc(src, b);
        REQUIRE(b.size() == 64 + size_t(calc_block_size(1, mask)) * 59);
        CalcFrame c;
        REQUIRE(decode_calc(b.data(), b.size(), c));
        CHECK(c.mask == mask);
        CHECK(c.body_count == 59);
        CHECK(c.avatar_name.view() == "演员一");
        bool same = true;
        for (int i = 0; i < 59; ++i) {
            const CalcBodyPart &x = src.parts[size_t(i)], &y = c.parts[size_t(i)];
            same = same && x.unknown01 == y.unknown01 && x.sensor_quat == y.sensor_quat && x.gyro == y.gyro &&
                   x.accel == y.accel && x.velocity == y.velocity && x.position == y.position &&
                   x.bone_quat == y.bone_quat && x.lost == y.lost;
        }
        CHECK(same);
    }
}

TEST_CASE("calc wire order inside a block follows the mask bits") {
    CalcFrame src = make_calc(0x40 | 0x80 | 0x04, 1);
    src.parts[0].gyro = {1, 2, 3};
    src.parts[0].bone_quat = {4, 5, 6, 7};
    src.parts[0].lost = 1;
    Bytes b;
    encode_calc(src, b);
    REQUIRE(b.size() == 64 + 32);
    float f[7];
    std::memcpy(f, b.data() + 64, 28);
    CHECK(f[0] == 1);
    CHECK(f[2] == 3);
    CHECK(f[3] == 4);
    CHECK(f[6] == 7);
    CHECK(wire_u32_at(b, 92) == 1);
}

TEST_CASE("calc frames that do not add up are rejected") {
    Bytes b = seed_calc_frame();
    CalcFrame c;
    std::string err;
    Bytes bad = b;
    bad[6] = 0x5d; // 4957 bytes: not a whole number of 84-byte blocks
    bad.push_back(0);
    CHECK_FALSE(decode_calc(bad.data(), bad.size(), c, &err));
    CHECK_FALSE(err.empty());
    CHECK_FALSE(decode_calc(b.data(), b.size() - 1, c, &err));
    bad = b;
    bad[63] = 0;
    CHECK_FALSE(decode_calc(bad.data(), bad.size(), c, &err));
    // Other categories: header only.
    bad = b;
    bad[50] = 2;
    REQUIRE(decode_calc(bad.data(), bad.size(), c, &err));
    CHECK(c.category == 2);
    CHECK(c.body_count == 0);
}

TEST_CASE("legacy calc: 16 floats per bone, quaternion W X Y Z, foot flags") {
    LegacyCalcFrame src = make_legacy_calc(59, 2, 3, "Avatar03", 123);
    Bytes b;
    encode_calc_legacy(src, b);
    REQUIRE(b.size() == 64 + 4 * (59 * 16 + 2));
    CHECK(b[0] == 0xFF);
    CHECK(b[1] == 0x88);
    CHECK(b[62] == 0xFF);
    CHECK(b[63] == 0x99);
    CHECK(wire_u32_at(b, 6) == 946);
    // Bone 1's quaternion W is float 16 + 6.
    float w;
    std::memcpy(&w, b.data() + 64 + 4 * (16 + 6), 4);
    CHECK(w == src.bones[1].quat_wxyz[0]);
    LegacyCalcFrame c;
    REQUIRE(decode_calc_legacy(b.data(), b.size(), c));
    CHECK(c.bone_count == 59);
    CHECK(c.extra_count == 2);
    CHECK(c.avatar_index == 3);
    CHECK(c.frame_index == 123);
    CHECK(c.avatar_name.view() == "Avatar03");
    CHECK(c.extra[1] == 1.0f);
    for (int i = 0; i < 59; ++i) {
        CHECK(c.bones[size_t(i)].position == src.bones[size_t(i)].position);
        CHECK(c.bones[size_t(i)].quat_wxyz == src.bones[size_t(i)].quat_wxyz);
        CHECK(c.bones[size_t(i)].gyro == src.bones[size_t(i)].gyro);
    }
    // The pre-b15 21-bone layout.
    LegacyCalcFrame small = make_legacy_calc(21, 2);
    b.clear();
    encode_calc_legacy(small, b);
    REQUIRE(decode_calc_legacy(b.data(), b.size(), c));
    CHECK(c.data_count == 338);
    CHECK(c.bone_count == 21);
}

TEST_CASE("calc decoding into an existing frame does not allocate") {
    Bytes b = seed_calc_frame();
    Bytes l;
    encode_calc_legacy(make_legacy_calc(), l);
    CalcFrame c;
    LegacyCalcFrame lc;
    AllocationScope scope;
    for (int i = 0; i < 50; ++i) {
        REQUIRE(decode_calc(b.data(), b.size(), c));
        REQUIRE(decode_calc_legacy(l.data(), l.size(), lc));
    }
    CHECK(scope.count() == 0);
}
