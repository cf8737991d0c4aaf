// BVH reader and writer: generic files, malformed input, lossless round trips, and the Axis files in
// ../shared/data checked against the protocol bone tables.
#include "core/io/bvh_file.h"
#include "core/retarget/auto_map.h"
#include "core/retarget/source_pose.h"
#include "retarget/retarget_test_util.h"

#include <cstring>
#include <doctest/doctest.h>

using namespace axis;

namespace {

const char* kSmall = "HIERARCHY\r\n"
                     "ROOT Hips\r\n"
                     "{\r\n"
                     "\tOFFSET 0.00 90.5 0\r\n"
                     "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\r\n"
                     "\tJOINT Left Up Leg\r\n" // names with spaces (3ds Max exports)
                     "\t{\r\n"
                     "\t\tOFFSET 9.25 0 0\r\n"
                     "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\r\n"
                     "\t\tEnd Site\r\n"
                     "\t\t{\r\n"
                     "\t\t\tOFFSET 0 -40 1e-3\r\n"
                     "\t\t}\r\n"
                     "\t}\r\n"
                     "\tJOINT Spine {\r\n"
                     "\t\tOFFSET 0 8 0\r\n"
                     "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\r\n"
                     "\t}\r\n"
                     "}\r\n"
                     "MOTION\r\n"
                     "Frames: 2\r\n"
                     "Frame Time: 0.0083333\r\n"
                     "1 2 3 4 5 6 7 8 9 10 11 12\r\n"
                     "-1.5 2.25e2 3 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 \r\n";

bool same_bits(float a, float b) {
    return std::memcmp(&a, &b, sizeof(float)) == 0;
}

void check_identical(const BvhFile& a, const BvhFile& b) {
    REQUIRE(a.joints.size() == b.joints.size());
    for (size_t i = 0; i < a.joints.size(); ++i) {
        CHECK(a.joints[i].name == b.joints[i].name);
        CHECK(a.joints[i].parent == b.joints[i].parent);
        CHECK(a.joints[i].channels == b.joints[i].channels);
        CHECK(a.joints[i].has_end_site == b.joints[i].has_end_site);
        for (int k = 0; k < 3; ++k) {
            CHECK(same_bits(a.joints[i].offset[k], b.joints[i].offset[k]));
            CHECK(same_bits(a.joints[i].end_site[k], b.joints[i].end_site[k]));
        }
    }
    CHECK(a.frame_count == b.frame_count);
    CHECK(a.frame_time == b.frame_time);
    REQUIRE(a.motion.size() == b.motion.size());
    size_t diff = 0;
    for (size_t i = 0; i < a.motion.size(); ++i) {
        diff += !same_bits(a.motion[i], b.motion[i]);
    }
    CHECK(diff == 0);
}

std::string shared(const char* file) {
    std::string dir = test::shared_data_dir();
    return dir.empty() ? "" : dir + "/" + file;
}

} // namespace

TEST_CASE("bvh: parses a generic file (CRLF, names with spaces, braces on the name line, End Site)") {
    BvhFile f;
    std::string err;
    REQUIRE_MESSAGE(parse_bvh(kSmall, f, &err), err);
    REQUIRE(f.joints.size() == 3);
    CHECK(f.joints[1].name == "Left Up Leg");
    CHECK(f.joints[1].parent == 0);
    CHECK(f.joints[2].name == "Spine");
    CHECK(f.joints[2].parent == 0);
    CHECK(f.joints[0].offset.y == 90.5f);
    CHECK(f.joints[1].has_end_site);
    CHECK(f.joints[1].end_site.z == 1e-3f);
    CHECK(f.joints[0].channels[3] == BvhChannel::Zrotation);
    CHECK(f.channel_count() == 12);
    CHECK(f.frame_count == 2);
    CHECK(f.frame_time == 0.0083333);
    CHECK(f.frame(1)[1] == 225.0f);
    CHECK(f.frame(1)[11] == 0.9f);
    CHECK(f.find_joint("Spine") == 2);
    CHECK(f.find_joint("Neck") == -1);
}

TEST_CASE("bvh: write then read is lossless to float precision") {
    BvhFile f;
    REQUIRE(parse_bvh(kSmall, f));
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-400, 400);
    for (float& v : f.motion) {
        v = u(rng); // arbitrary floats, not only short decimals
    }
    f.joints[2].offset = glm::vec3(u(rng), 1e-7f, -3.4e12f);
    f.frame_time = 1.0 / 90;
    BvhFile g;
    std::string err;
    REQUIRE_MESSAGE(parse_bvh(write_bvh(f), g, &err), err);
    check_identical(f, g);
    // And through a file on disk.
    std::string path = "build/test_bvh_roundtrip.bvh";
    REQUIRE_MESSAGE(write_bvh_file(path, f, &err), err);
    BvhFile h;
    REQUIRE_MESSAGE(read_bvh_file(path, h, &err), err);
    check_identical(f, h);
    std::remove(path.c_str());
}

TEST_CASE("bvh: malformed input fails with the line number") {
    struct Case {
        const char* text;
        const char* says;
    };
    const Case cases[] = {
        {"", "empty"},
        {"HIERARCHY\nROOT Hips\n{\nOFFSET 0 0\n}\nMOTION\nFrames: 0\nFrame Time: 0.1\n",
         "line 4: bad OFFSET"},
        {"HIERARCHY\nROOT Hips\n{\nCHANNELS 2 Xposition Wrotation\n}\nMOTION\nFrames: 0\nFrame Time: 0.1\n",
         "unknown channel"},
        {"HIERARCHY\nROOT Hips\n{\nCHANNELS 1 Xposition\n", "missing MOTION"},
        {"HIERARCHY\nROOT Hips\n{\nCHANNELS 1 Xposition\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1\n",
         "expected 2"},
        {"HIERARCHY\nROOT Hips\n{\nCHANNELS 1 Xposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2\n",
         "line 9: more motion values"},
        {"HIERARCHY\nROOT Hips\n{\nCHANNELS 1 Xposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\nabc\n",
         "bad number"},
        {"HIERARCHY\nJOINT Hips\n{\n}\nMOTION\n", "line 2: JOINT outside"},
        {"HIERARCHY\nROOT Hips\n{\n}\n}\nMOTION\n", "line 5: unexpected '}'"},
        {"HIERARCHY\nROOT Hips\n{\n}\nMOTION\nFrames: -1\nFrame Time: 0.1\n", "bad frame count"},
    };
    for (const Case& c : cases) {
        BvhFile f;
        std::string err;
        INFO(c.text);
        CHECK_FALSE(parse_bvh(c.text, f, &err));
        CHECK_MESSAGE(err.find(c.says) != std::string::npos, err);
    }
    BvhFile f;
    std::string err;
    CHECK_FALSE(read_bvh_file("build/does/not/exist.bvh", f, &err));
    CHECK(err.find("cannot open") != std::string::npos);
}

TEST_CASE("bvh: the protocol bone tables match the Axis hierarchies in ../shared/data" *
          doctest::skip(test::shared_data_absent("bone tables vs the Axis hierarchies"))) {
    struct Case {
        const char* file;
        SkeletonKind kind;
    };
    for (Case c : {Case{"axis_hierarchy_PNS.bvh", SkeletonKind::AxisStudio},
                   Case{"axis_hierarchy_PN_Pro.bvh", SkeletonKind::AxisNeuron}}) {
        INFO(std::string(c.file));
        BvhFile f;
        std::string err;
        REQUIRE_MESSAGE(read_bvh_file(shared(c.file), f, &err), err);
        const BoneTable& t = bone_table(c.kind);
        REQUIRE(f.joints.size() == size_t(kBoneCount));
        CHECK(f.frame_count == 0);
        float max_offset_err = 0;
        for (int i = 0; i < kBoneCount; ++i) {
            CHECK(f.joints[size_t(i)].name == t.names[size_t(i)]);
            CHECK(f.joints[size_t(i)].parent == t.parents[size_t(i)]);
            CHECK(f.joints[size_t(i)].channels.size() == 6);
            max_offset_err =
                std::max(max_offset_err, glm::length(f.joints[size_t(i)].offset - t.rest_offsets[size_t(i)]));
        }
        MESSAGE(std::string(c.file) << ": max rest offset difference " << max_offset_err << " cm");
        CHECK(max_offset_err < 1e-4f);
        // The same file as a source skeleton.
        SourceSkeleton s = SourceSkeleton::standard(c.kind);
        SourceSkeleton from_file = s;
        REQUIRE_MESSAGE(from_file.set_from_bvh(f, &err), err);
        CHECK(from_file.hips_height() == doctest::Approx(s.hips_height()));
        // And round-trips through the writer bit for bit.
        BvhFile g;
        REQUIRE(parse_bvh(write_bvh(f), g, &err));
        check_identical(f, g);
    }
    // The wrong skeleton kind is refused.
    BvhFile pro;
    REQUIRE(read_bvh_file(shared("axis_hierarchy_PN_Pro.bvh"), pro));
    SourceSkeleton studio = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    std::string err;
    CHECK_FALSE(studio.set_from_bvh(pro, &err));
    // The thumb-open template: same names and parents, other thumb offsets.
    BvhFile open;
    REQUIRE(read_bvh_file(shared("axis_hierarchy_PNS_-_Thumb_open.bvh"), open, &err));
    REQUIRE(open.joints.size() == size_t(kBoneCount));
    CHECK(studio.set_from_bvh(open, &err));
}

TEST_CASE("bvh: the Axis Neuron sample motion parses, poses, and round-trips" *
          doctest::skip(test::shared_data_absent("Axis Neuron sample motion round trip"))) {
    BvhFile f;
    std::string err;
    REQUIRE_MESSAGE(read_bvh_file(shared("axis_neuron_sample_motion.bvh"), f, &err), err);
    CHECK(f.joints.size() == size_t(kBoneCount));
    CHECK(f.frame_count == 2);
    CHECK(f.frame_time == 0.008);
    CHECK(f.channel_count() == 354);
    CHECK(f.frame(0)[0] == -8.964398f);
    CHECK(f.frame(0)[1] == 108.673515f);
    CHECK(f.find_joint("Spine3") == 10);
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisNeuron);
    REQUIRE(s.set_from_bvh(f, &err));
    SourcePose p;
    REQUIRE(pose_from_bvh_row(s, f, 0, p));
    CHECK(p.global_position[0].y == doctest::Approx(1.08673515f));
    // Head above hips, feet near the floor: a standing performer.
    int head = find_bone(s.kind, "Head"), lfoot = find_bone(s.kind, "LeftFoot");
    CHECK(p.global_position[size_t(head)].y > p.global_position[0].y + 0.4f);
    CHECK(p.global_position[size_t(lfoot)].y < 0.25f);
    CHECK(p.local_rotation[1] ==
          euler_to_quat({f.frame(0)[9], f.frame(0)[10], f.frame(0)[11]}, RotationOrder::YXZ));
    BvhFile g;
    REQUIRE(parse_bvh(write_bvh(f), g, &err));
    check_identical(f, g);
}

TEST_CASE("bvh: a row in another rotation order poses the same as YXZ") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    std::mt19937 rng(40);
    SourcePose want = test::random_pose(s, rng);
    for (RotationOrder order : {RotationOrder::YXZ, RotationOrder::ZXY, RotationOrder::XYZ}) {
        BvhFile f;
        std::string_view letters = to_string(order);
        for (int b = 0; b < kBoneCount; ++b) {
            BvhJoint j;
            j.name = std::string(bone_table(s.kind).names[size_t(b)]);
            j.parent = s.parents[size_t(b)];
            j.offset = s.rest_offsets[size_t(b)] * 100.0f;
            if (b == 0) {
                j.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
            }
            for (char c : letters) {
                j.channels.push_back(BvhChannel(int(BvhChannel::Xrotation) + (c - 'X')));
            }
            f.joints.push_back(j);
        }
        f.frame_count = 1;
        f.frame_time = 0.01;
        for (int b = 0; b < kBoneCount; ++b) {
            if (b == 0) {
                glm::vec3 h = want.local_position[0] * 100.0f;
                f.motion.insert(f.motion.end(), {h.x, h.y, h.z});
            }
            glm::vec3 e = quat_to_euler(want.local_rotation[size_t(b)], order);
            f.motion.insert(f.motion.end(), {e.x, e.y, e.z});
        }
        BvhFile g;
        std::string err;
        REQUIRE_MESSAGE(parse_bvh(write_bvh(f), g, &err), err);
        SourcePose got;
        REQUIRE(pose_from_bvh_row(s, g, 0, got));
        float worst = 0;
        for (int b = 0; b < kBoneCount; ++b) {
            worst = std::max(worst,
                             glm::length(got.global_position[size_t(b)] - want.global_position[size_t(b)]));
        }
        CHECK(worst < 1e-5f);
    }
}

TEST_CASE("bvh: the sample motion retargets onto a humanoid-named rig with finite, scaled output" *
          doctest::skip(test::shared_data_absent("sample motion retarget"))) {
    BvhFile f;
    std::string err;
    REQUIRE_MESSAGE(read_bvh_file(shared("axis_neuron_sample_motion.bvh"), f, &err), err);
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisNeuron);
    REQUIRE(s.set_from_bvh(f, &err));
    // The performer's skeleton as a rig, renamed to SkeletonProfileHumanoid names where they exist,
    // at 80 % scale.
    const char* rename[][2] = {{"Spine1", "Chest"},
                               {"Spine2", "UpperChest"},
                               {"LeftArm", "LeftUpperArm"},
                               {"LeftForeArm", "LeftLowerArm"},
                               {"RightArm", "RightUpperArm"},
                               {"RightForeArm", "RightLowerArm"},
                               {"LeftUpLeg", "LeftUpperLeg"},
                               {"LeftLeg", "LeftLowerLeg"},
                               {"RightUpLeg", "RightUpperLeg"},
                               {"RightLeg", "RightLowerLeg"}};
    SourceSkeleton small = s;
    for (auto& o : small.rest_offsets) {
        o *= 0.8f;
    }
    TargetSkeleton t = test::copy_of_source(small);
    for (auto& r : rename) {
        t.names[size_t(t.find(r[0]))] = r[1];
    }
    AutoMapResult am = auto_map(s.kind, t);
    Retargeter rt;
    REQUIRE(rt.setup(s, t, am.mapping, &err));
    CHECK(am.mapping.target[size_t(find_bone(s.kind, "Spine1"))] == t.find("Chest"));
    CHECK(rt.hips_scale() == doctest::Approx(0.8f).epsilon(1e-5));
    TargetPose out;
    out.resize(t.size());
    for (int fr = 0; fr < f.frame_count; ++fr) {
        SourcePose p;
        // The rig was built from the hierarchy's offsets; the rows' own joint positions differ from
        // them by up to a centimetre in this file, so compare against the hierarchy.
        REQUIRE(pose_from_bvh_row(s, f, fr, p, OffsetSource::Skeleton));
        rt.retarget(p, out);
        TargetPose fk = out;
        std::vector<int> order;
        REQUIRE(t.processing_order(order));
        forward_kinematics(t, order, fk);
        for (int b = 0; b < t.size(); ++b) {
            CHECK(std::isfinite(fk.global[size_t(b)].position.x + fk.global[size_t(b)].rotation.w));
            // Same shape at 80 %: every joint relative to the hips scales by 0.8.
            glm::vec3 src = p.global_position[size_t(b)] - p.global_position[0];
            glm::vec3 dst = fk.global[size_t(b)].position - fk.global[0].position;
            CHECK(glm::length(dst - 0.8f * src) < 1e-4f);
        }
    }
}

TEST_CASE("bvh: mutated files never crash the reader, and accepted ones are consistent") {
    BvhFile base;
    REQUIRE(parse_bvh(kSmall, base));
    const std::string text = write_bvh(base);
    std::mt19937 rng(77);
    const char alphabet[] = "{} \n\t0123456789.-eEJOINTROOTEnd SiteOFFSETCHANNELSMOTIONFrames:Time:Xposition";
    int accepted = 0;
    for (int iter = 0; iter < 3000; ++iter) {
        std::string m = text;
        int edits = 1 + int(rng() % 4);
        for (int e = 0; e < edits; ++e) {
            size_t at = rng() % (m.size() + 1);
            switch (rng() % 3) {
            case 0:
                m.insert(at, 1, alphabet[rng() % (sizeof(alphabet) - 1)]);
                break;
            case 1:
                if (at < m.size()) {
                    m.erase(at, 1 + rng() % 8);
                }
                break;
            default:
                m = m.substr(0, at);
                break;
            }
        }
        BvhFile f;
        std::string err;
        if (parse_bvh(m, f, &err)) {
            ++accepted;
            CHECK(f.motion.size() == size_t(f.channel_count()) * size_t(f.frame_count));
            for (const BvhJoint& j : f.joints) {
                CHECK(j.parent < int(f.joints.size()));
            }
        } else {
            CHECK(err.rfind("BVH line ", 0) == 0);
        }
    }
    MESSAGE("mutated BVH files accepted: " << accepted << " of 3000");
    // A huge frame count with no data is refused without reserving memory for it.
    BvhFile f;
    std::string err;
    CHECK_FALSE(
        parse_bvh("HIERARCHY\nROOT H\n{\nCHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation "
                  "Zrotation\n}\nMOTION\nFrames: 300000000\nFrame Time: 0.1\n1 2 3\n",
                  f, &err));
}

TEST_CASE(
    "bvh: joints out of depth-first order are written depth-first with their columns; deep files are fine") {
    BvhFile f;
    auto joint = [](const char* name, int parent, int channels) {
        BvhJoint j;
        j.name = name;
        j.parent = parent;
        for (int c = 0; c < channels; ++c) {
            j.channels.push_back(BvhChannel(3 + c));
        }
        return j;
    };
    f.joints = {joint("Hips", -1, 3), joint("Spine", 0, 3), joint("Leg", 0, 2), joint("Head", 1, 1)};
    f.frame_count = 1;
    f.frame_time = 0.02;
    f.motion = {1, 2, 3, 10, 20, 30, 100, 200, 1000}; // Hips, Spine, Leg, Head
    BvhFile g;
    std::string err;
    REQUIRE_MESSAGE(parse_bvh(write_bvh(f), g, &err), err);
    REQUIRE(g.joints.size() == 4);
    CHECK(g.joints[2].name == "Head"); // depth-first: Hips, Spine, Head, Leg
    CHECK(g.joints[2].parent == 1);
    CHECK(g.joints[3].parent == 0);
    CHECK(std::vector<float>(g.motion.begin(), g.motion.end()) ==
          std::vector<float>{1, 2, 3, 10, 20, 30, 1000, 100, 200});

    // 20000 nested joints: neither the reader nor the writer recurses.
    std::string deep = "HIERARCHY\n";
    const int depth = 20000;
    for (int i = 0; i < depth; ++i) {
        deep += (i ? "JOINT j" : "ROOT j") + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation\n";
    }
    deep += std::string(depth, '}') + "\nMOTION\nFrames: 1\nFrame Time: 0.1\n";
    for (int i = 0; i < depth; ++i) {
        deep += "0 ";
    }
    deep += "\n";
    // Closing braces must be on their own lines.
    std::string fixed;
    for (char c : deep) {
        fixed += c;
        if (c == '}') {
            fixed += '\n';
        }
    }
    BvhFile d;
    REQUIRE_MESSAGE(parse_bvh(fixed, d, &err), err);
    CHECK(d.joints.size() == size_t(depth));
    BvhFile d2;
    REQUIRE(parse_bvh(write_bvh(d), d2, &err));
    CHECK(d2.joints.size() == size_t(depth));
    CHECK(d2.joints.back().parent == depth - 2);
}
