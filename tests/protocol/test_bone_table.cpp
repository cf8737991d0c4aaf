// The two 59-joint bone tables, checked against docs/protocol.md §5 and, when present, against the
// reference BVH hierarchies in ../shared/data (parsed here with a minimal reader of our own).
#include "core/protocol/bone_table.h"
#include "support/shared_data.h"

#include <algorithm>
#include <doctest/doctest.h>
#include <sstream>
#include <string>
#include <vector>

using namespace axis;

namespace {

struct Joint {
    std::string name;
    int parent;
    glm::vec3 offset;
};

// HIERARCHY section only: ROOT/JOINT names, nesting, OFFSETs (End Sites skipped).
std::vector<Joint> parse_hierarchy(const std::string& text) {
    std::istringstream in(text);
    std::vector<Joint> joints;
    std::vector<int> stack; // joint index per open brace, -2 for End Site
    int pending = -1;
    std::string tok;
    while (in >> tok) {
        if (tok == "ROOT" || tok == "JOINT") {
            std::string name;
            in >> name;
            int parent = -1;
            for (auto it = stack.rbegin(); it != stack.rend(); ++it) {
                if (*it >= 0) {
                    parent = *it;
                    break;
                }
            }
            joints.push_back({name, parent, glm::vec3(0)});
            pending = int(joints.size()) - 1;
        } else if (tok == "End") {
            in >> tok;
            pending = -2;
        } else if (tok == "{") {
            stack.push_back(pending);
        } else if (tok == "}") {
            stack.pop_back();
        } else if (tok == "OFFSET") {
            glm::vec3 v;
            in >> v.x >> v.y >> v.z;
            if (!stack.empty() && stack.back() >= 0) {
                joints[size_t(stack.back())].offset = v;
            }
        } else if (tok == "MOTION") {
            break;
        }
    }
    return joints;
}

void check_against_file(SkeletonKind kind, const char* file) {
    std::string dir = axis::test::shared_data_dir();
    if (dir.empty()) {
        MESSAGE("../shared/data not found: skipping the comparison with ", std::string(file));
        return;
    }
    std::string text;
    REQUIRE(axis::test::read_text_file(dir + file, text));
    std::vector<Joint> joints = parse_hierarchy(text);
    REQUIRE(joints.size() == size_t(kBoneCount));
    const BoneTable& table = bone_table(kind);
    for (int i = 0; i < kBoneCount; ++i) {
        CAPTURE(i);
        CHECK(table.names[size_t(i)] == joints[size_t(i)].name);
        CHECK(table.parents[size_t(i)] == joints[size_t(i)].parent);
        for (int k = 0; k < 3; ++k) {
            CHECK(table.rest_offsets[size_t(i)][k] ==
                  doctest::Approx(joints[size_t(i)].offset[k]).epsilon(1e-6));
        }
    }
}

} // namespace

TEST_CASE("Axis Studio bone table matches docs/protocol.md §5.1") {
    const BoneTable& t = bone_table(SkeletonKind::AxisStudio);
    CHECK(t.kind == SkeletonKind::AxisStudio);
    CHECK(t.names[0] == "Hips");
    CHECK(t.parents[0] == -1);
    CHECK(t.names[10] == "Neck");
    CHECK(t.names[11] == "Neck1");
    CHECK(t.names[12] == "Head");
    CHECK(t.parents[13] == 9); // RightShoulder under Spine2
    CHECK(t.parents[36] == 9);
    CHECK(t.names[58] == "LeftHandPinky3");
    CHECK(t.parents[58] == 57);
    CHECK(t.parents[20] == 16); // RightInHandIndex under RightHand
    CHECK(t.parents[40] == 39);
    for (int i = 1; i < kBoneCount; ++i) {
        CHECK(t.parents[size_t(i)] >= 0);
        CHECK(t.parents[size_t(i)] < i); // parents come first: one forward pass is enough for FK
    }
    CHECK(t.rest_offsets[0].y == doctest::Approx(91.43f));
    CHECK(t.rest_offsets[1].x == doctest::Approx(-9.25f));
    // The left arm, which bone_table.cpp mirrors from the right: by hand from PNS.bvh.
    CHECK(t.names[36] == "LeftShoulder");
    CHECK(t.names[51] == "LeftInHandRing");
    CHECK(t.parents[37] == 36);
    CHECK(t.parents[51] == 39);
    CHECK(t.rest_offsets[40] == glm::vec3(2.489f, 0.19f, 3.121f));
    CHECK(t.rest_offsets[51] == glm::vec3(3.365f, 0.538f, -0.129f));
    CHECK(find_bone(SkeletonKind::AxisStudio, "Neck1") == 11);
    CHECK(find_bone(SkeletonKind::AxisStudio, "Spine3") == -1);
    CHECK(find_bone(SkeletonKind::AxisStudio, "LeftHand") == 39);
}

TEST_CASE("Axis Neuron (legacy) bone table: Spine3, no Neck1, shoulders under Spine3") {
    const BoneTable& t = bone_table(SkeletonKind::AxisNeuron);
    CHECK(t.names[10] == "Spine3");
    CHECK(t.parents[10] == 9);
    CHECK(t.names[11] == "Neck");
    CHECK(t.parents[11] == 10);
    CHECK(t.names[12] == "Head");
    CHECK(t.parents[13] == 10);
    CHECK(t.parents[36] == 10);
    CHECK(find_bone(SkeletonKind::AxisNeuron, "Neck1") == -1);
    CHECK(find_bone(SkeletonKind::AxisNeuron, "Spine3") == 10);
    // Same indices as Axis Studio away from 10-13.
    const BoneTable& s = bone_table(SkeletonKind::AxisStudio);
    for (int i = 0; i < kBoneCount; ++i) {
        if (i < 10 || i > 12) {
            CHECK(t.names[size_t(i)] == s.names[size_t(i)]);
        }
    }
}

TEST_CASE("Axis Neuron table = Axis Studio table + the docs/protocol.md §5.2 delta, nothing else") {
    // Written out here from PN Pro.bvh and §5.2, not read from bone_table.cpp's delta: which rows
    // differ, and how.
    const BoneTable& s = bone_table(SkeletonKind::AxisStudio);
    const BoneTable& n = bone_table(SkeletonKind::AxisNeuron);
    const std::vector<int> renamed = {10, 11};                    // Neck -> Spine3, Neck1 -> Neck
    const std::vector<int> reparented = {13, 36};                 // the shoulders: Spine2 -> Spine3
    const std::vector<int> moved = {7, 8, 9, 10, 11, 12, 13, 36}; // PN Pro's spine, neck, shoulders
    auto in = [](const std::vector<int>& rows, int i) {
        return std::find(rows.begin(), rows.end(), i) != rows.end();
    };
    for (int i = 0; i < kBoneCount; ++i) {
        CAPTURE(i);
        const size_t k = size_t(i);
        CHECK((n.names[k] != s.names[k]) == in(renamed, i));
        CHECK((n.parents[k] != s.parents[k]) == in(reparented, i));
        CHECK((n.rest_offsets[k] != s.rest_offsets[k]) == in(moved, i));
    }
    // The differing rows, by hand from PN Pro.bvh.
    struct Row {
        int bone;
        const char* name;
        int parent;
        glm::vec3 offset;
    };
    const Row neuron[] = {
        {7, "Spine", 0, {0, 14.782f, 0}},
        {8, "Spine1", 7, {0, 10.003f, 0}},
        {9, "Spine2", 8, {0, 10.416f, 0}},
        {10, "Spine3", 9, {0, 10.003f, 0}},
        {11, "Neck", 10, {0, 10.692f, 0}},
        {12, "Head", 11, {0, 9.47f, 0}},
        {13, "RightShoulder", 10, {-2.792f, 5.108f, 0}},
        {36, "LeftShoulder", 10, {2.792f, 5.108f, 0}},
    };
    for (const Row& r : neuron) {
        CAPTURE(r.bone);
        const size_t k = size_t(r.bone);
        CHECK(n.names[k] == r.name);
        CHECK(n.parents[k] == r.parent);
        CHECK(n.rest_offsets[k] == r.offset);
    }
    // And the Axis Studio rows they replace (PNS.bvh): the same names moved by one at 10 and 11.
    CHECK(s.names[10] == "Neck");
    CHECK(s.names[11] == "Neck1");
    CHECK(s.rest_offsets[7] == glm::vec3(0, 7.818f, 0));
    CHECK(s.rest_offsets[13] == glm::vec3(-2.792f, 12.843f, 0));
    // Shared rows are the same values, e.g. a leg and a finger.
    CHECK(n.rest_offsets[1] == glm::vec3(-9.25f, 0, 0));
    CHECK(n.rest_offsets[58] == glm::vec3(1.742f, 0, 0));
    CHECK(n.parents[40] == 39);
}

TEST_CASE("legacy calc body-part order maps onto BVH indices (docs/protocol.md §5.3)") {
    CHECK(legacy_calc_to_bvh_index(0) == 0);
    CHECK(legacy_calc_to_bvh_index(7) == find_bone(SkeletonKind::AxisStudio, "RightShoulder"));
    CHECK(legacy_calc_to_bvh_index(14) == find_bone(SkeletonKind::AxisStudio, "LeftHand"));
    CHECK(legacy_calc_to_bvh_index(15) == find_bone(SkeletonKind::AxisStudio, "Head"));
    CHECK(legacy_calc_to_bvh_index(20) == find_bone(SkeletonKind::AxisStudio, "Spine"));
    CHECK(legacy_calc_to_bvh_index(21) == find_bone(SkeletonKind::AxisStudio, "RightHandThumb1"));
    CHECK(legacy_calc_to_bvh_index(40) == find_bone(SkeletonKind::AxisStudio, "LeftHandThumb1"));
    CHECK(legacy_calc_to_bvh_index(59) == -1);
    std::vector<int> seen(kBoneCount, 0);
    for (int i = 0; i < kBoneCount; ++i) {
        seen[size_t(legacy_calc_to_bvh_index(i))]++;
    }
    CHECK(std::count(seen.begin(), seen.end(), 1) == kBoneCount); // a permutation
}

TEST_CASE("bone tables match ../shared/data hierarchies (skips when absent)" *
          doctest::skip(axis::test::shared_data_absent("bone tables match ../shared/data hierarchies"))) {
    check_against_file(SkeletonKind::AxisStudio, "axis_hierarchy_PNS.bvh");
    check_against_file(SkeletonKind::AxisNeuron, "axis_hierarchy_PN_Pro.bvh");
}
