// Mapping validation and the per-kind Axis bone lists the mapping UI shows.
#include "core/protocol/calc_frame.h"
#include "core/retarget/bone_mask.h"
#include "core/retarget/mapping_validation.h"
#include "retarget/retarget_test_util.h"

#include <algorithm>
#include <doctest/doctest.h>

using namespace axis;
using namespace axis::test;

namespace {

bool has(const std::vector<std::string_view>& names, std::string_view name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

bool mentions(const std::vector<std::string>& problems, std::string_view text) {
    for (const std::string& p : problems) {
        if (p.find(text) != std::string::npos) {
            return true;
        }
    }
    return false;
}

// Every bone of `kind` onto the same-named bone of a copy of its skeleton.
std::vector<MappingEntry> identity_map(SkeletonKind kind) {
    std::vector<MappingEntry> map;
    for (std::string_view name : bone_table(kind).names) {
        map.push_back({std::string(name), std::string(name)});
    }
    return map;
}

} // namespace

TEST_CASE("mapping names: Axis Neuron lists Spine3 and no Neck1, Axis Studio the other way round") {
    const auto neuron_body = axis_bone_names(SkeletonKind::AxisNeuron, kGroupBody);
    const auto studio_body = axis_bone_names(SkeletonKind::AxisStudio, kGroupBody);
    CHECK(has(neuron_body, "Spine3"));
    CHECK_FALSE(has(neuron_body, "Neck1"));
    CHECK(has(studio_body, "Neck1"));
    CHECK_FALSE(has(studio_body, "Spine3"));
    CHECK(neuron_body.size() == studio_body.size());
    const auto left = axis_bone_names(SkeletonKind::AxisNeuron, kGroupLeftHand);
    const auto right = axis_bone_names(SkeletonKind::AxisNeuron, kGroupRightHand);
    CHECK(has(left, "LeftHandThumb1"));
    CHECK_FALSE(has(left, "RightHandThumb1"));
    CHECK(neuron_body.size() + left.size() + right.size() == size_t(kBoneCount));
    CHECK(axis_bone_names(SkeletonKind::AxisNeuron, kGroupAll).size() == size_t(kBoneCount));
    // The required bones exist under both kinds.
    for (std::string_view r : required_bones()) {
        CHECK(find_bone(SkeletonKind::AxisNeuron, r) >= 0);
        CHECK(find_bone(SkeletonKind::AxisStudio, r) >= 0);
    }
}

TEST_CASE("mapping validation: a full Axis Neuron map on its own skeleton is clean; the Studio map is not") {
    const SourceSkeleton neuron = SourceSkeleton::standard(SkeletonKind::AxisNeuron);
    const TargetSkeleton rig = copy_of_source(neuron);
    CHECK(validate_mapping(SkeletonKind::AxisNeuron, identity_map(SkeletonKind::AxisNeuron), &rig).empty());
    // An Axis Studio map read for an Axis Neuron stream names a bone the stream does not have.
    const auto problems =
        validate_mapping(SkeletonKind::AxisNeuron, identity_map(SkeletonKind::AxisStudio), &rig);
    CHECK(mentions(problems, "\"Neck1\" is not a bone of the source skeleton."));
    CHECK_FALSE(skeleton_kind_mismatch(SkeletonKind::AxisStudio, SkeletonKind::AxisNeuron).empty());
    CHECK(skeleton_kind_mismatch(SkeletonKind::AxisNeuron, SkeletonKind::AxisNeuron).empty());
}

TEST_CASE("mapping validation: required bones, unknown targets, doubles and parent order") {
    const SourceSkeleton studio = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const TargetSkeleton rig = copy_of_source(studio);
    std::vector<MappingEntry> map = identity_map(SkeletonKind::AxisStudio);
    map.erase(
        std::remove_if(map.begin(), map.end(), [](const MappingEntry& e) { return e.axis_bone == "Head"; }),
        map.end());
    auto problems = validate_mapping(SkeletonKind::AxisStudio, map, nullptr);
    REQUIRE(problems.size() == 1);
    CHECK(problems[0] == "Required bone \"Head\" is not mapped.");

    map = identity_map(SkeletonKind::AxisStudio);
    for (MappingEntry& e : map) {
        if (e.axis_bone == "LeftHandThumb1") {
            e.target_bone = "Thumb";
        } else if (e.axis_bone == "RightHandThumb1") {
            e.target_bone = "LeftHandThumb2";
        } else if (e.axis_bone == "LeftForeArm") {
            e.target_bone = "RightForeArm"; // left arm chain now crosses to the right side
        } else if (e.axis_bone == "RightForeArm") {
            e.target_bone = "";
        }
    }
    problems = validate_mapping(SkeletonKind::AxisStudio, map, &rig, "Rig");
    CHECK(mentions(problems, "\"LeftHandThumb1\" maps to \"Thumb\", which is not a bone of Rig."));
    CHECK(mentions(problems, "Target bone \"LeftHandThumb2\" is used twice"));
    CHECK(mentions(problems, "Required bone \"RightForeArm\" is not mapped."));
    CHECK(mentions(problems, "Broken parent order: \"RightForeArm\" (LeftForeArm) is not below \"LeftArm\""));
}

TEST_CASE("legacy Calc quaternions reorder from w,x,y,z to x,y,z,w") {
    LegacyCalcBone bone;
    bone.quat_wxyz = glm::vec4(0.5f, 0.1f, 0.2f, 0.3f);
    CHECK(bone.quat_xyzw() == glm::vec4(0.1f, 0.2f, 0.3f, 0.5f));
}
