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
