// Generation C trailing sections (protocol.md §2.4.1): rigid bodies and grounding, decoded from
// frames built byte by byte from the documented layout; damaged counts lose only the sections.
#include "core/protocol/bone_table.h"
#include "core/protocol/gen_c_sections.h"
#include "protocol/protocol_fixtures.h"

#include <cstring>
#include <doctest/doctest.h>

using namespace axis;
using namespace axis::test;

namespace {

void put32(Bytes& b, uint32_t v) {
    for (int i = 0; i < 4; ++i) {
        b.push_back(uint8_t(v >> (8 * i)));
    }
}
void putf(Bytes& b, float f) {
    uint32_t v;
    std::memcpy(&v, &f, 4);
    put32(b, v);
}

// A gen C frame: the header and floats from the encoder (gen B layout, §2.2), the sections
// appended here by hand from the §2.4.1 tables.
Bytes gen_c_frame(uint32_t frame_index, bool grounding, uint32_t rigid_count_on_wire, int rigid_records,
                  uint32_t points, uint32_t bones_count_on_wire, const std::vector<uint32_t>& bones) {
    BvhFrame f = make_bvh(true, false, 3, "prop", frame_index, 5);
    f.version = grounding ? kVersionGenCGrounding : kVersionGenC;
    f.generation = HeaderGeneration::B; // header only: the encoder adds no sections for gen B
    f.raw58 = grounding ? 0x40000000u : 0;
    Bytes b;
    encode_bvh(f, b);
    put32(b, rigid_count_on_wire);
    for (int i = 0; i < rigid_records; ++i) {
        put32(b, uint32_t(100 + i));            // id
        put32(b, 0xA5A5A5A5u);                  // not read by the SDK
        put32(b, i == 0 ? 10u : kNoStudioBone); // right hand, or none
        put32(b, uint32_t(-2 - i));             // status
        putf(b, 10.0f + float(i));
        putf(b, 20.0f);
        putf(b, -30.0f);
        putf(b, 0.0f); // x
        putf(b, 0.6f); // y
        putf(b, 0.0f); // z
        putf(b, 0.8f); // w
    }
    if (grounding) {
        put32(b, points);
        for (uint32_t i = 0; i < points; ++i) {
            put32(b, 3 + 3 * i); // right foot, left foot
            put32(b, 7);
            for (int k = 0; k < 30; ++k) {
                putf(b, float(k) + 0.5f);
            }
        }
        put32(b, bones_count_on_wire);
        for (uint32_t bone : bones) {
            put32(b, bone);
        }
    }
    return b;
}

} // namespace

TEST_CASE("gen C: rigid-body records decode id, joint, status, position and x,y,z,w rotation") {
    Bytes b = gen_c_frame(1, false, 2, 2, 0, 0, {});
    CHECK(b.size() == 1480 + 4 + 2 * 44);
    BvhFrame f;
    REQUIRE(decode_bvh(b.data(), b.size(), f));
    const GenCSections& s = f.gen_c;
    CHECK_FALSE(s.damaged);
    CHECK_FALSE(s.has_grounding);
    REQUIRE(s.rigid_count == 2);
    CHECK(s.rigid[0].id == 100);
    CHECK(s.rigid[0].unknown4 == 0xA5A5A5A5u);
    CHECK(s.rigid[0].studio_bone == 10);
    CHECK(studio_bone_joint(s.rigid[0].studio_bone) == find_bone(SkeletonKind::AxisStudio, "RightHand"));
    CHECK(s.rigid[1].studio_bone == kNoStudioBone);
    CHECK(s.rigid[0].status == -2);
    CHECK(s.rigid[1].position == glm::vec3(11, 20, -30));
    CHECK(s.rigid[0].rotation.x == 0.0f);
    CHECK(s.rigid[0].rotation.y == 0.6f);
    CHECK(s.rigid[0].rotation.w == 0.8f);
    // The pose decodes as before.
    CHECK(f.data_count == 354);
    // The encoder writes the same bytes back.
    f.generation = HeaderGeneration::C;
    Bytes again;
    encode_bvh(f, again);
    CHECK(again == b);
}

TEST_CASE("gen C 2.1.0.4 with bit 30: groundable points and grounded bones") {
    Bytes b = gen_c_frame(2, true, 1, 1, 2, 3, {3, 6, 200});
    BvhFrame f;
    REQUIRE(decode_bvh(b.data(), b.size(), f));
    const GenCSections& s = f.gen_c;
    REQUIRE(s.has_grounding);
    CHECK(s.rigid_count == 1);
    REQUIRE(s.point_count == 2);
    CHECK(s.points[1].studio_bone == 6);
    CHECK(s.points[1].lowest_index == 7);
    CHECK(s.points[1].values[29] == 29.5f);
    CHECK(s.grounded_total == 3);
    CHECK(s.grounded(3));
    CHECK(s.grounded(6));
    CHECK(s.grounded(200));
    CHECK_FALSE(s.grounded(4));
    // Without bit 30 the same version has no grounding sections.
    Bytes plain = gen_c_frame(3, false, 0, 0, 0, 0, {});
    plain[2] = 4;
    plain[3] = 0;
    plain[4] = 1; // version 2.1.0.4, bit 30 clear
    REQUIRE(decode_bvh(plain.data(), plain.size(), f));
    CHECK_FALSE(f.gen_c.has_grounding);
    CHECK(f.gen_c.rigid_count == 0);
}

TEST_CASE("gen C: counts that overrun the frame lose the sections, not the pose") {
    Bytes b = gen_c_frame(4, true, 1, 1, 0, 9, {3}); // says 9 grounding bones, has 1
    BvhFrame f;
    REQUIRE(decode_bvh(b.data(), b.size(), f));
    CHECK(f.gen_c.damaged);
    CHECK(f.gen_c.rigid_count == 0);
    CHECK(f.data_count == 354);
    // A later good frame decodes its sections again into the same BvhFrame.
    Bytes good = gen_c_frame(5, false, 1, 1, 0, 0, {});
    REQUIRE(decode_bvh(good.data(), good.size(), f));
    CHECK_FALSE(f.gen_c.damaged);
    CHECK(f.gen_c.rigid_count == 1);
    // Gen B frames carry none.
    Bytes gen_b;
    encode_bvh(make_bvh(true, false), gen_b);
    REQUIRE(decode_bvh(gen_b.data(), gen_b.size(), f));
    CHECK(f.gen_c.rigid_total == 0);
}

TEST_CASE("gen C framing: a rigid-body count too large but within limits does not swallow the next frame") {
    // Frame 1 says 3 rigid bodies but carries 1; the count fits in the bytes of frame 2.
    Bytes stream = gen_c_frame(1, false, 3, 1, 0, 0, {});
    Bytes second = gen_c_frame(2, false, 1, 1, 0, 0, {});
    Bytes third = gen_c_frame(3, true, 2, 2, 1, 1, {6});
    stream.insert(stream.end(), second.begin(), second.end());
    stream.insert(stream.end(), third.begin(), third.end());
    for (size_t chunk : {size_t(1), size_t(50), size_t(700), stream.size()}) {
        const FramedOutput out = run_framer(stream, [chunk](size_t) { return chunk; });
        std::vector<uint32_t> frames;
        std::vector<bool> damaged;
        for (const Bytes& f : out.frames) {
            BvhFrame bvh;
            REQUIRE(decode_bvh(f.data(), f.size(), bvh));
            frames.push_back(bvh.frame_index);
            damaged.push_back(bvh.gen_c.damaged);
        }
        CHECK(frames == std::vector<uint32_t>{1, 2, 3});
        CHECK(damaged == std::vector<bool>{true, false, false});
    }
}

TEST_CASE("studio bone ids map onto the Axis Studio joints, fingers with their end-site gaps") {
    auto joint = [](const char* name) { return find_bone(SkeletonKind::AxisStudio, name); };
    CHECK(studio_bone_joint(0) == joint("Hips"));
    CHECK(studio_bone_joint(6) == joint("LeftFoot"));
    CHECK(studio_bone_joint(14) == joint("LeftHand"));
    CHECK(studio_bone_joint(15) == joint("Head"));
    CHECK(studio_bone_joint(145) == joint("Neck1"));
    CHECK(studio_bone_joint(17) == -1); // Spine3: not in the Axis Studio skeleton
    CHECK(studio_bone_joint(20) == joint("Spine"));
    CHECK(studio_bone_joint(25) == joint("RightHandThumb1"));
    CHECK(studio_bone_joint(28) == -1);
    CHECK(studio_bone_joint(29) == joint("RightInHandIndex"));
    CHECK(studio_bone_joint(47) == joint("RightHandPinky3"));
    CHECK(studio_bone_joint(56) == joint("LeftHandThumb1"));
    CHECK(studio_bone_joint(75) == joint("LeftInHandPinky"));
    CHECK(studio_bone_joint(78) == joint("LeftHandPinky3"));
    CHECK(studio_bone_joint(79) == -1);
    CHECK(studio_bone_joint(kNoStudioBone) == -1);
}
