// BvhLayout, the one description of where a BVH frame's values sit (docs/protocol.md §2.5), and
// the BVH file channels that spell one joint of it (bvh_channels.h).
#include "core/io/bvh_channels.h"
#include "core/io/bvh_file.h"
#include "core/protocol/bvh_layout.h"
#include "core/protocol/decoder.h"
#include "core/protocol/encoder.h"
#include "support/shared_data.h"

#include <doctest/doctest.h>
#include <string>

using namespace axis;

TEST_CASE("BvhLayout: the four DataCounts of docs/protocol.md §2.5, and back") {
    struct Case {
        bool disp, ref;
        int count;
    };
    for (Case c :
         {Case{false, false, 180}, Case{true, false, 354}, Case{false, true, 186}, Case{true, true, 360}}) {
        CAPTURE(c.count);
        const BvhLayout layout{c.disp, c.ref};
        CHECK(layout.value_count(59) == c.count);
        CHECK(layout.joint_count(c.count) == 59);
        const BvhLayout back = BvhLayout::from_value_count(c.count);
        CHECK(back.with_disp == c.disp);
        CHECK(back.with_ref == c.ref);
        CHECK(bvh_value_count(59, c.disp, c.ref) == c.count);
    }
    // Any other count: rotations only, no reference.
    CHECK_FALSE(BvhLayout::from_value_count(181).with_disp);
    CHECK_FALSE(BvhLayout::from_value_count(181).with_ref);
}

TEST_CASE("BvhLayout: joints follow one another without gaps, Hips always with a position") {
    for (int flags = 0; flags < 4; ++flags) {
        const BvhLayout layout{(flags & 1) != 0, (flags & 2) != 0};
        CAPTURE(flags);
        CHECK(layout.offset(0) == layout.reference_values());
        CHECK(layout.has_position(0));
        CHECK(layout.channel_count(0) == 6);
        for (int j = 0; j < 60; ++j) {
            CAPTURE(j);
            CHECK(layout.has_position(j) == (j == 0 || layout.with_disp));
            CHECK(layout.rotation_offset(j) == layout.offset(j) + (layout.has_position(j) ? 3 : 0));
            CHECK(layout.offset(j + 1) == layout.offset(j) + layout.channel_count(j));
            CHECK(layout.value_count(j + 1) == layout.offset(j + 1));
            CHECK(layout.joint_count(layout.value_count(j + 1)) == j + 1);
            // A partial joint does not count.
            CHECK(layout.joint_count(layout.value_count(j + 1) + 2) == j + 1);
        }
        CHECK(layout.joint_count(layout.reference_values() + 5) == 0); // not even Hips
        CHECK(layout.value_count(0) == layout.reference_values());
    }
    // By hand: without displacement joint 1's rotation follows Hips' six values; with a reference
    // and displacement joint 2's position starts after 6 + 2 * 6 values.
    CHECK(BvhLayout{false, false}.rotation_offset(1) == 6);
    CHECK(BvhLayout{false, false}.offset(2) == 9);
    CHECK(BvhLayout{true, true}.offset(2) == 18);
    CHECK(BvhLayout{true, true}.rotation_offset(2) == 21);
}

TEST_CASE("BvhLayout: the decoded frame's accessors and the encoder agree with it") {
    for (int flags = 0; flags < 4; ++flags) {
        CAPTURE(flags);
        BvhFrame f;
        f.with_disp = (flags & 1) != 0;
        f.with_ref = (flags & 2) != 0;
        f.avatar_name.assign("chr00"); // string frames need a name
        f.data_count = uint16_t(f.layout().value_count(59));
        for (int i = 0; i < f.data_count; ++i) {
            f.values[size_t(i)] = float(i);
        }
        std::vector<uint8_t> bytes;
        encode_bvh_string(f, bytes);
        BvhFrame g;
        REQUIRE(decode_bvh_string(bytes.data(), bytes.size(), g, nullptr));
        CHECK(g.with_disp == f.with_disp); // from the count alone
        CHECK(g.with_ref == f.with_ref);
        REQUIRE(g.joint_count() == 59);
        std::array<glm::quat, 59> quats;
        g.rotations(quats.data(), 59);
        for (int j = 0; j < 59; ++j) {
            CAPTURE(j);
            const float r = float(f.layout().rotation_offset(j));
            CHECK(g.euler(j) == glm::vec3(r, r + 1, r + 2));
            CHECK(quats[size_t(j)] == g.rotation(j));
            CHECK(g.has_position(j) == f.layout().has_position(j));
            if (g.has_position(j)) {
                const float p = float(f.layout().offset(j));
                CHECK(g.position(j) == glm::vec3(p, p + 1, p + 2));
            }
        }
        if (f.with_ref) {
            CHECK(g.reference_position() == glm::vec3(0, 1, 2));
            CHECK(g.reference_euler() == glm::vec3(3, 4, 5));
        }
    }
}

TEST_CASE("BVH file channels: one joint of the Axis layout, names, and generic rotation orders") {
    using C = BvhChannel;
    CHECK(axis_joint_channels(true, RotationOrder::YXZ) ==
          std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Yrotation, C::Xrotation, C::Zrotation});
    CHECK(axis_joint_channels(false, RotationOrder::ZXY) ==
          std::vector<C>{C::Zrotation, C::Xrotation, C::Yrotation});
    for (bool position : {false, true}) {
        for (RotationOrder order : {RotationOrder::XYZ, RotationOrder::XZY, RotationOrder::YXZ,
                                    RotationOrder::YZX, RotationOrder::ZXY, RotationOrder::ZYX}) {
            bool got_position = !position;
            RotationOrder got = RotationOrder::XYZ;
            REQUIRE(parse_axis_joint_channels(axis_joint_channels(position, order), got_position, got));
            CHECK(got_position == position);
            CHECK(got == order);
            CHECK(int(axis_joint_channels(position, order).size()) ==
                  BvhLayout{position, false}.channel_count(1));
        }
    }
    bool p;
    RotationOrder o = RotationOrder::XYZ;
    // Rotations before positions, a missing position axis, two rotations: not the Axis layout.
    CHECK_FALSE(parse_axis_joint_channels(
        {C::Zrotation, C::Xrotation, C::Yrotation, C::Xposition, C::Yposition, C::Zposition}, p, o));
    CHECK_FALSE(parse_axis_joint_channels({C::Xposition, C::Yposition, C::Zrotation, C::Xrotation}, p, o));
    CHECK_FALSE(parse_axis_joint_channels({C::Xrotation, C::Xrotation, C::Yrotation}, p, o));
    // A generic file's rotation order, wherever its rotation channels stand.
    REQUIRE(
        rotation_channel_order({C::Zrotation, C::Xposition, C::Xrotation, C::Yposition, C::Yrotation}, o));
    CHECK(o == RotationOrder::ZXY);
    CHECK_FALSE(rotation_channel_order({C::Xposition, C::Xrotation}, o));
    for (int i = 0; i < 6; ++i) {
        C c;
        REQUIRE(parse_channel_name(channel_name(C(i)), c));
        CHECK(c == C(i));
    }
    C c;
    CHECK(parse_channel_name("yROTATION", c));
    CHECK(c == C::Yrotation);
    CHECK_FALSE(parse_channel_name("Wrotation", c));
}

TEST_CASE("BVH file channels: every joint of the Axis templates is the Axis layout, YXZ, with position" *
          doctest::skip(axis::test::shared_data_absent("Axis template channels"))) {
    for (const char* name : {"axis_hierarchy_PNS.bvh", "axis_hierarchy_PN_Pro.bvh"}) {
        CAPTURE(name);
        BvhFile file;
        std::string error;
        REQUIRE_MESSAGE(read_bvh_file(axis::test::shared_data_dir() + name, file, &error), error);
        REQUIRE(file.joints.size() == 59);
        for (const BvhJoint& j : file.joints) {
            CAPTURE(j.name);
            bool position = false;
            RotationOrder order = RotationOrder::XYZ;
            CHECK(parse_axis_joint_channels(j.channels, position, order));
            CHECK(position);
            CHECK(order == RotationOrder::YXZ);
        }
    }
}
