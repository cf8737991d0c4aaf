// BVH binary and string decoding: the seed's real header and numbers, all four value layouts,
// header generations A/B/C, names, timecode, and encoder round trips.
#include "protocol/protocol_fixtures.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>
#include <glm/gtc/quaternion.hpp>

using namespace axis;
using namespace axis::test;

TEST_CASE("seed frame: header fields and the tutorial's numbers") {
    Bytes b = seed_bvh_frame();
    REQUIRE(b.size() == 1480);
    BvhFrame f;
    std::string err;
    REQUIRE(decode_bvh(b.data(), b.size(), f, &err));
    CHECK(f.generation == HeaderGeneration::B);
    CHECK(f.version.to_string() == "1.1.0.1");
    CHECK(f.data_count == 354);
    CHECK(f.with_disp);
    CHECK_FALSE(f.with_ref);
    CHECK(f.avatar_index == 0);
    CHECK(f.avatar_name.view() == "chr00");
    CHECK(f.frame_index == 2);
    CHECK(f.raw50 == 1);
    CHECK(f.raw54 == 0);
    CHECK(f.raw58 == 0);
    CHECK_FALSE(f.timecode.has_value());
    // 01df92bf: Hips X position as printed by the tutorial.
    CHECK(double(f.values[0]) == -1.1474305391311646);
    CHECK(double(f.position(0).x) == -1.1474305391311646);
    CHECK(f.position(0).y == doctest::Approx(96.59).epsilon(0.001));
    // RightUpLeg X offset -11.0 (000030c1).
    CHECK(f.position(1).x == -11.0f);
    CHECK(f.joint_count() == 59);
}

TEST_CASE("value layouts 180/186/354/360 map onto per-bone accessors") {
    struct Case {
        bool disp, ref;
        int count;
    } cases[] = {{false, false, 180}, {false, true, 186}, {true, false, 354}, {true, true, 360}};
    for (const Case& c : cases) {
        CAPTURE(c.count);
        BvhFrame src = make_bvh(c.disp, c.ref, 0, "chr00", 5, 42);
        REQUIRE(src.data_count == c.count);
        Bytes b = encode(src);
        REQUIRE(b.size() == 64 + 4 * size_t(c.count));
        BvhFrame f;
        REQUIRE(decode_bvh(b.data(), b.size(), f));
        CHECK(f.data_count == c.count);
        CHECK(f.with_disp == c.disp);
        CHECK(f.with_ref == c.ref);
        CHECK(f.joint_count() == 59);
        const int ref = c.ref ? 6 : 0;
        // Hips: position then rotation at the start (after the reference node).
        CHECK(f.value_offset(0) == ref);
        CHECK(f.has_position(0));
        CHECK(f.position(0) == glm::vec3(f.values[ref], f.values[ref + 1], f.values[ref + 2]));
        CHECK(f.euler(0) == glm::vec3(f.values[ref + 3], f.values[ref + 4], f.values[ref + 5]));
        // RightUpLeg and the last joint.
        for (int bone : {1, 30, 58}) {
            CAPTURE(bone);
            int off = c.disp ? ref + 6 * bone : ref + 3 + 3 * bone;
            CHECK(f.value_offset(bone) == off);
            CHECK(f.has_position(bone) == c.disp);
            int rot = c.disp ? off + 3 : off;
            CHECK(f.euler(bone) == glm::vec3(f.values[rot], f.values[rot + 1], f.values[rot + 2]));
            if (c.disp) {
                CHECK(f.position(bone) == bone_table(SkeletonKind::AxisStudio).rest_offsets[size_t(bone)]);
            } else {
                CHECK(f.position(bone) == glm::vec3(0));
            }
            glm::quat q = f.rotation(bone);
            glm::quat expect = euler_to_quat(f.euler(bone), RotationOrder::YXZ);
            CHECK(std::abs(glm::dot(q, expect)) == doctest::Approx(1.0f));
        }
        glm::quat all[61];
        f.rotations(all, 61);
        bool same = true;
        for (int bone = 0; bone < 59; ++bone) {
            same = same && all[bone] == f.rotation(bone);
        }
        CHECK(same);
        CHECK(all[59] == glm::quat(1, 0, 0, 0));
        CHECK(all[60] == glm::quat(1, 0, 0, 0));
        if (c.ref) {
            CHECK(f.reference_position() == glm::vec3(f.values[0], f.values[1], f.values[2]));
            CHECK(f.reference_euler() == glm::vec3(f.values[3], f.values[4], f.values[5]));
        } else {
            CHECK(f.reference_position() == glm::vec3(0));
        }
        // Every value survives the trip bit for bit.
        CHECK(std::memcmp(f.values.data(), src.values.data(), 4 * size_t(c.count)) == 0);
        // Out-of-range bones are harmless.
        CHECK(f.position(59) == glm::vec3(0));
        CHECK(f.euler(-1) == glm::vec3(0));
    }
}

TEST_CASE("generation A header (1.0.0.3) decodes its wider fields") {
    BvhFrame src = make_bvh(false, false, 3, "Avatar03", 77, 5);
    src.version = kVersionGenA;
    src.generation = HeaderGeneration::A;
    Bytes b = encode(src);
    REQUIRE(b.size() == 64 + 180 * 4);
    // The layout is the documented one, not just our own encoder's view of it.
    CHECK(wire_u32_at(b, 6) == 180);
    CHECK(wire_u32_at(b, 18) == 3);
    CHECK(std::string(reinterpret_cast<const char*>(b.data() + 22)) == "Avatar03");
    CHECK(wire_u32_at(b, 58) == 77);
    BvhFrame f;
    REQUIRE(decode_bvh(b.data(), b.size(), f));
    CHECK(f.generation == HeaderGeneration::A);
    CHECK(f.version.to_string() == "1.0.0.3");
    CHECK(f.data_count == 180);
    CHECK(f.avatar_index == 3);
    CHECK(f.avatar_name.view() == "Avatar03");
    CHECK(f.frame_index == 77);
    CHECK_FALSE(f.with_disp);
    CHECK(std::memcmp(f.values.data(), src.values.data(), 180 * 4) == 0);
}

TEST_CASE("generation B byte layout matches docs/protocol.md §2.2") {
    BvhFrame src = make_bvh(true, true, 0x01020304, "abc", 0x0A0B0C0D, 9);
    src.raw50 = 0x11223344;
    src.raw58 = 0x55667788;
    Timecode tc;
    tc.hour = 13;
    tc.minute = 59;
    tc.second = 58;
    tc.frame = 23;
    tc.rate_code = 5;
    src.timecode = tc;
    Bytes b = encode(src);
    CHECK(b[0] == 0xFF);
    CHECK(b[1] == 0xDD);
    CHECK(Bytes(b.begin() + 2, b.begin() + 6) == from_hex("01000101"));
    CHECK(b[6] == 0x68); // 360
    CHECK(b[7] == 0x01);
    CHECK(b[8] == 1);
    CHECK(b[9] == 1);
    CHECK(Bytes(b.begin() + 10, b.begin() + 14) == from_hex("04030201"));
    CHECK(b[14] == 'a');
    CHECK(b[17] == 0);
    CHECK(Bytes(b.begin() + 46, b.begin() + 50) == from_hex("0d0c0b0a"));
    CHECK(wire_u32_at(b, 50) == 0x11223344);
    CHECK(wire_u32_at(b, 54) == tc.pack());
    CHECK(wire_u32_at(b, 58) == 0x55667788);
    CHECK(b[62] == 0xFF);
    CHECK(b[63] == 0xEE);
    BvhFrame f;
    REQUIRE(decode_bvh(b.data(), b.size(), f));
    REQUIRE(f.timecode.has_value());
    CHECK(f.timecode->hour == 13);
    CHECK(f.timecode->minute == 59);
    CHECK(f.timecode->second == 58);
    CHECK(f.timecode->frame == 23);
    CHECK(f.timecode->rate_code == 5);
    CHECK(f.raw54 == tc.pack());
    // Bits 0-9 frame, 10-15 second, 16-21 minute, 22-26 hour, 27-31 rate.
    CHECK(tc.pack() == (23u | 58u << 10 | 59u << 16 | 13u << 22 | 5u << 27));
}

TEST_CASE("generation C frames decode header and floats, trailing sections ignored") {
    BvhFrame src = make_bvh(true, false, 1, "v2", 10, 2);
    src.version = kVersionGenC;
    src.generation = HeaderGeneration::C;
    Bytes b = encode(src);
    CHECK(b.size() == 1480 + 4);
    CHECK(wire_u32_at(b, 1480) == 0); // no rigid bodies
    BvhFrame f;
    REQUIRE(decode_bvh(b.data(), b.size(), f));
    CHECK(f.generation == HeaderGeneration::C);
    CHECK(f.version.to_string() == "2.0.0.0");
    CHECK(std::memcmp(f.values.data(), src.values.data(), 354 * 4) == 0);
    // 2.1.0.4 with the grounding flag: two more empty counts.
    src.version = kVersionGenCGrounding;
    src.raw58 = 0x40000000;
    Bytes g = encode(src);
    CHECK(g.size() == 1480 + 12);
    // Wall-clock flag (bit 31): u32@54 is not a timecode.
    src.raw58 = 0x80000000;
    src.timecode.reset();
    src.raw54 = 0x12345;
    Bytes w = encode(src);
    REQUIRE(decode_bvh(w.data(), w.size(), f));
    CHECK_FALSE(f.timecode.has_value());
    CHECK(f.raw54 == 0x12345);
}

TEST_CASE("avatar names: Chinese UTF-8, and 32 bytes with no NUL") {
    const std::string chinese = "演员一";
    BvhFrame src = make_bvh(true, false, 2, chinese);
    Bytes b = encode(src);
    BvhFrame f;
    REQUIRE(decode_bvh(b.data(), b.size(), f));
    CHECK(f.avatar_name.view() == chinese);
    CHECK(f.avatar_name.view().size() == 9);

    const std::string full = "ABCDEFGHIJKLMNOPQRSTUVWXYZ012345"; // exactly 32 bytes
    REQUIRE(full.size() == 32);
    src.avatar_name.assign(full);
    b = encode(src);
    CHECK(std::memcmp(b.data() + 14, full.data(), 32) == 0); // no NUL anywhere in the field
    CHECK(b[46] == uint8_t(src.frame_index));                // and the frame index right behind it
    REQUIRE(decode_bvh(b.data(), b.size(), f));
    CHECK(f.avatar_name.view() == full);
    CHECK(f.frame_index == src.frame_index);
}

TEST_CASE("avatar names longer than 32 bytes are cut at a character boundary") {
    AvatarName n;
    n.assign("演员一演员一演员一演员一");      // 12 characters, 36 bytes
    CHECK(n.view() == "演员一演员一演员一演"); // 10 characters, 30 bytes
    n.assign("ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789");
    CHECK(n.view() == "ABCDEFGHIJKLMNOPQRSTUVWXYZ012345");
    // On the wire the field is taken as it is, even if a sender cut a character in half.
    uint8_t field[32];
    std::memset(field, 'a', 32);
    field[31] = 0xE6;
    n.from_wire(field);
    CHECK(n.view().size() == 32);
    CHECK(uint8_t(n.view()[31]) == 0xE6);
}

TEST_CASE("decode_bvh rejects malformed frames with a message") {
    Bytes b = seed_bvh_frame();
    BvhFrame f;
    std::string err;
    CHECK_FALSE(decode_bvh(b.data(), 63, f, &err));
    CHECK(err.find("64") != std::string::npos);
    CHECK_FALSE(decode_bvh(b.data(), b.size() - 1, f, &err));
    Bytes bad = b;
    bad[62] = 0;
    CHECK_FALSE(decode_bvh(bad.data(), bad.size(), f, &err));
    bad = b;
    bad[6] = 0xFF;
    bad[7] = 0xFF; // DataCount 65535
    CHECK_FALSE(decode_bvh(bad.data(), bad.size(), f, &err));
    bad = b;
    bad[5] = 3; // version 3.x
    CHECK_FALSE(decode_bvh(bad.data(), bad.size(), f, &err));
}

TEST_CASE("decoding into an existing frame does not allocate") {
    Bytes b = seed_bvh_frame();
    Bytes c = encode(make_bvh(false, true, 1, "演员一"));
    BvhFrame f;
    AllocationScope scope;
    for (int i = 0; i < 100; ++i) {
        REQUIRE(decode_bvh(b.data(), b.size(), f));
        REQUIRE(decode_bvh(c.data(), c.size(), f));
        glm::quat q = f.rotation(10);
        REQUIRE(std::isfinite(q.w));
    }
    CHECK(scope.count() == 0);
}

TEST_CASE("string frames: encode with %.9g and decode back bit for bit") {
    for (bool crlf : {true, false}) {
        for (bool disp : {true, false}) {
            BvhFrame src = make_bvh(disp, false, 4, "演员一", 0, 17);
            src.values[1] = -1.1474305391311646f;
            src.values[2] = 1e-30f;
            src.values[3] = -3.4e38f;
            Bytes b;
            encode_bvh_string(src, b, crlf);
            std::string text(b.begin(), b.end());
            CHECK(text.rfind("4 演员一 ", 0) == 0);
            CHECK(text.find(crlf ? " ||\r\n" : " ||") == text.size() - (crlf ? 5 : 3));
            BvhFrame f;
            std::string err;
            REQUIRE(decode_bvh_string(b.data(), b.size(), f, &err));
            CHECK(f.kind == FrameKind::BvhString);
            CHECK(f.generation == HeaderGeneration::None);
            CHECK(f.avatar_index == 4);
            CHECK(f.avatar_name.view() == "演员一");
            CHECK(f.data_count == src.data_count);
            CHECK(f.with_disp == disp);
            CHECK(std::memcmp(f.values.data(), src.values.data(), 4 * size_t(src.data_count)) == 0);
            CHECK(f.frame_index == 0);
        }
    }
}

TEST_CASE("string frames from other writers: %f, NUL after literals, tabs, leading plus") {
    std::string text = "0 Avatar00 ";
    text.push_back('\0');
    text += "1.000000\t-2.500000 +3.25 0.000000 -0.000000 7 ||\r\n";
    BvhFrame f;
    REQUIRE(decode_bvh_string(reinterpret_cast<const uint8_t*>(text.data()), text.size(), f));
    CHECK(f.data_count == 6);
    CHECK(f.values[0] == 1.0f);
    CHECK(f.values[1] == -2.5f);
    CHECK(f.values[2] == 3.25f);
    CHECK(std::signbit(f.values[4]));
    CHECK(f.values[5] == 7.0f);
    CHECK(f.avatar_name.view() == "Avatar00");
    const char* bad[] = {"0 Avatar00 1.0 2.0", "x Avatar 1 ||", "0 1.5 2.0 ||",
                         "0 Av 1..2.3x ||",    "0 Av ||",       "0 Av 1.0e ||"};
    for (const char* s : bad) {
        CAPTURE(s);
        std::string err;
        CHECK_FALSE(decode_bvh_string(reinterpret_cast<const uint8_t*>(s), std::strlen(s), f, &err));
        CHECK_FALSE(err.empty());
    }
}
