// The XR body-tracker joints built from the Axis source pose (src/core/xr, docs/xr_trackers.md).
#include "core/retarget/auto_map.h"
#include "core/retarget/retargeter.h"
#include "core/xr/xr_body_map.h"
#include "retarget/retarget_test_util.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>
#include <set>
#include <string>
#include <vector>

using namespace axis;
using axis::test::angle_deg;
using axis::test::random_pose;
using axis::test::random_rotation;

namespace {

// A rig with SkeletonProfileHumanoid's bone names and hierarchy (no eyes or jaw) and the given
// random rest rotations: rotations stand in for the profile's reference pose, whatever it is.
TargetSkeleton profile_rig(std::mt19937& rng) {
    TargetSkeleton t;
    auto add = [&](const std::string& name, const std::string& parent) {
        BoneTransform rest;
        rest.rotation = random_rotation(rng);
        rest.position = glm::vec3(0, 0.1f, 0);
        t.add_bone(name, parent.empty() ? -1 : t.find(parent), rest);
    };
    add("Root", "");
    add("Hips", "Root");
    add("Spine", "Hips");
    add("Chest", "Spine");
    add("UpperChest", "Chest");
    add("Neck", "UpperChest");
    add("Head", "Neck");
    for (std::string s : {"Left", "Right"}) {
        add(s + "Shoulder", "UpperChest");
        add(s + "UpperArm", s + "Shoulder");
        add(s + "LowerArm", s + "UpperArm");
        add(s + "Hand", s + "LowerArm");
        add(s + "ThumbMetacarpal", s + "Hand");
        add(s + "ThumbProximal", s + "ThumbMetacarpal");
        add(s + "ThumbDistal", s + "ThumbProximal");
        for (std::string f : {"Index", "Middle", "Ring", "Little"}) {
            add(s + f + "Proximal", s + "Hand");
            add(s + f + "Intermediate", s + f + "Proximal");
            add(s + f + "Distal", s + f + "Intermediate");
        }
        add(s + "UpperLeg", "Hips");
        add(s + "LowerLeg", s + "UpperLeg");
        add(s + "Foot", s + "LowerLeg");
        add(s + "Toes", s + "Foot");
    }
    return t;
}

// Global rest rotations of a rig.
std::vector<glm::quat> global_rests(const TargetSkeleton& t) {
    std::vector<glm::quat> out;
    for (const BoneTransform& g : test::rest_pose(t).global) {
        out.push_back(g.rotation);
    }
    return out;
}

// The reference argument of XrBodyMap::setup, read off a profile-named rig the way the Godot
// publisher reads it off SkeletonProfileHumanoid.
std::array<glm::quat, kXrBodyJointCount> reference_from(const TargetSkeleton& t) {
    const std::vector<glm::quat> g = global_rests(t);
    std::array<glm::quat, kXrBodyJointCount> ref;
    for (int j = 0; j < kXrBodyJointCount; ++j) {
        const int b = t.find(xr_joint_bone_name(XrBodyMap::reference_joint(j)));
        REQUIRE_MESSAGE(b >= 0, xr_joint_bone_name(j));
        ref[size_t(j)] = g[size_t(b)];
    }
    return ref;
}

std::array<glm::quat, kXrBodyJointCount> identity_reference() {
    std::array<glm::quat, kXrBodyJointCount> ref;
    ref.fill(glm::quat(1, 0, 0, 0));
    return ref;
}

} // namespace

TEST_CASE("xr joints: Godot's enum layout and the bone names XRBodyModifier3D looks for") {
    CHECK(xr_joint_bone_name(xr_joint::Root) == "Root");
    CHECK(xr_joint_bone_name(xr_joint::HeadTip) == "HeadTip");
    CHECK(xr_joint_bone_name(xr_joint::RightToes) == "RightToes");
    CHECK(xr_joint_bone_name(22) == "LeftHand");
    CHECK(xr_joint_bone_name(23) == "LeftPalm");
    CHECK(xr_joint_bone_name(24) == "LeftWrist");
    CHECK(xr_joint_bone_name(25) == "LeftThumbMetacarpal");
    CHECK(xr_joint_bone_name(28) == "LeftThumbTip");
    CHECK(xr_joint_bone_name(29) == "LeftIndexMetacarpal");
    CHECK(xr_joint_bone_name(48) == "LeftLittleTip");
    CHECK(xr_joint_bone_name(xr_joint::RightHand) == "RightHand");
    CHECK(xr_joint_bone_name(75) == "RightLittleTip");
    CHECK(xr_joint_bone_name(76).empty());
    CHECK(xr_body_joint_of_hand(XrSide::Right, kXrHandJointCount - 1) == kXrBodyJointCount - 1);
    std::set<std::string_view> seen;
    for (int j = 0; j < kXrBodyJointCount; ++j) {
        CHECK_FALSE(xr_joint_bone_name(j).empty());
        CHECK(seen.insert(xr_joint_bone_name(j)).second);
    }
}

TEST_CASE("xr body map: every Axis bone drives a joint or folds into one (both skeletons)") {
    for (SkeletonKind kind : {SkeletonKind::AxisStudio, SkeletonKind::AxisNeuron}) {
        SourceSkeleton s = SourceSkeleton::standard(kind);
        XrBodyMap map;
        std::string error;
        REQUIRE_MESSAGE(map.setup(s, identity_reference(), &error), error);
        std::set<int> driving;
        for (int j = 0; j < kXrBodyJointCount; ++j) {
            REQUIRE(map.source(j).bone >= 0);
            if (map.source(j).rule == XrJointRule::Bone) {
                driving.insert(map.source(j).bone);
            }
        }
        const int folded = find_bone(kind, kind == SkeletonKind::AxisStudio ? "Neck1" : "Spine3");
        CHECK(int(driving.size()) == kBoneCount - 1);
        CHECK(driving.count(folded) == 0);
        // Its rotation still reaches the joints below it through their global rotations.
        CHECK(driving.count(s.parents[size_t(folded)]) == 1);
    }
}

TEST_CASE("xr body map: the joint table agrees with auto_map onto SkeletonProfileHumanoid names") {
    std::mt19937 rng(3);
    const TargetSkeleton t = profile_rig(rng);
    for (SkeletonKind kind : {SkeletonKind::AxisStudio, SkeletonKind::AxisNeuron}) {
        XrBodyMap map;
        REQUIRE(map.setup(SourceSkeleton::standard(kind), identity_reference()));
        const AutoMapResult auto_mapped = auto_map(kind, t);
        int compared = 0;
        for (int j = 0; j < kXrBodyJointCount; ++j) {
            const int b = t.find(xr_joint_bone_name(j));
            if (b < 0 || map.source(j).rule != XrJointRule::Bone) {
                continue; // joints the profile lacks, and the estimated toes
            }
            INFO(xr_joint_bone_name(j));
            CHECK(auto_mapped.mapping.target[size_t(map.source(j).bone)] == b);
            ++compared;
        }
        CHECK(compared == 6 + 2 * (3 + 3 + 1 + 3 + 4 * 3));
    }
}

TEST_CASE("xr body map: the Axis T-pose is the reference pose; estimated joints lie along their bone") {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    std::mt19937 rng(5);
    const auto ref = reference_from(profile_rig(rng));
    XrBodyMap map;
    REQUIRE(map.setup(s, ref));
    const SourcePose rest = SourcePose::rest(s);
    XrBodyPose xr;
    map.convert(rest, xr);
    for (int j = 0; j < kXrBodyJointCount; ++j) {
        INFO(xr_joint_bone_name(j));
        CHECK(angle_deg(xr.rotation[size_t(j)], ref[size_t(j)]) < 1e-3f);
        const XrJointSource& src = map.source(j);
        if (src.rule == XrJointRule::Bone) {
            CHECK(glm::length(xr.position[size_t(j)] - rest.global_position[size_t(src.bone)]) < 1e-6f);
            CHECK(xr.flags[size_t(j)] == kXrJointTracked);
        }
    }
    auto pos = [&](int j) { return xr.position[size_t(j)]; };
    CHECK(glm::length(pos(xr_joint::Root)) < 1e-6f);
    CHECK(xr.flags[xr_joint::Root] == kXrJointTracked);
    // Estimated joints: flagged valid but not tracked, and where a body has them.
    for (int j : {int(xr_joint::HeadTip), int(xr_joint::LeftToes), int(xr_joint::RightToes),
                  xr_body_joint_of_hand(XrSide::Left, xr_hand_joint::ThumbTip),
                  xr_body_joint_of_hand(XrSide::Right, xr_hand_joint::finger_base(4) + 4)}) {
        INFO(xr_joint_bone_name(j));
        CHECK(xr.flags[size_t(j)] == kXrJointEstimated);
        CHECK(map.source(j).rule == XrJointRule::Offset);
    }
    CHECK(pos(xr_joint::HeadTip).y - pos(xr_joint::Head).y == doctest::Approx(0.0947f).epsilon(1e-3));
    CHECK(pos(xr_joint::LeftToes).z > pos(xr_joint::LeftFoot).z + 0.1f);
    CHECK(pos(xr_joint::LeftToes).y < pos(xr_joint::LeftFoot).y - 0.05f);
    CHECK(pos(xr_joint::LeftToes).y > 0.0f); // above the floor
    const int left_index_tip = xr_body_joint_of_hand(XrSide::Left, xr_hand_joint::finger_base(1) + 4);
    const float distal_length = glm::length(pos(left_index_tip - 1) - pos(left_index_tip - 2));
    CHECK(glm::length(pos(left_index_tip) - pos(left_index_tip - 1)) == doctest::Approx(distal_length));
    CHECK(pos(left_index_tip).x > pos(left_index_tip - 1).x); // the left hand points to +X
    // Palm: half way along the middle metacarpal, turned like the hand in the T-pose.
    const int palm = xr_body_joint_of_hand(XrSide::Left, xr_hand_joint::Palm);
    const int middle = xr_body_joint_of_hand(XrSide::Left, xr_hand_joint::finger_base(2));
    CHECK(glm::length(pos(palm) - 0.5f * (pos(middle) + pos(middle + 1))) < 1e-6f);
    CHECK(angle_deg(xr.rotation[size_t(palm)], ref[xr_joint::LeftHand]) < 1e-3f);
    // Wrist and hand are the same joint.
    const int wrist = xr_body_joint_of_hand(XrSide::Left, xr_hand_joint::Wrist);
    CHECK(glm::length(pos(wrist) - pos(xr_joint::LeftHand)) < 1e-6f);
}

TEST_CASE("xr body map: XRBodyModifier3D's maths on the joints gives AxisMocapModifier3D's pose") {
    // XRBodyModifier3D: bone pose = parent_joint^-1 * joint, on a rig whose rests are the reference.
    // The retargeter on the same rig (auto-mapped, default calibration) is the other path.
    for (SkeletonKind kind : {SkeletonKind::AxisStudio, SkeletonKind::AxisNeuron}) {
        const SourceSkeleton s = SourceSkeleton::standard(kind);
        std::mt19937 rng(11);
        const TargetSkeleton t = profile_rig(rng);
        XrBodyMap map;
        REQUIRE(map.setup(s, reference_from(t)));
        Retargeter rt;
        REQUIRE(rt.setup(s, t, auto_map(kind, t).mapping));
        std::vector<int> order;
        REQUIRE(t.processing_order(order));
        std::vector<int> joint_of(size_t(t.size()), -1);
        for (int j = 0; j < kXrBodyJointCount; ++j) {
            const int b = t.find(xr_joint_bone_name(j));
            if (b >= 0) {
                joint_of[size_t(b)] = j;
            }
        }
        TargetPose out, xr_rig;
        out.resize(t.size());
        xr_rig.resize(t.size());
        XrBodyPose xr;
        float max_error = 0;
        for (int trial = 0; trial < 40; ++trial) {
            const SourcePose p = random_pose(s, rng, 70);
            rt.retarget(p, out);
            map.convert(p, xr);
            for (int b = 0; b < t.size(); ++b) {
                const int j = joint_of[size_t(b)];
                const int parent = t.parents[size_t(b)];
                const int pj = parent < 0 ? xr_joint::Root : joint_of[size_t(parent)];
                REQUIRE(j >= 0);
                REQUIRE(pj >= 0);
                xr_rig.local[size_t(b)].rotation =
                    j == xr_joint::Root ? glm::quat(1, 0, 0, 0)
                                        : glm::inverse(xr.rotation[size_t(pj)]) * xr.rotation[size_t(j)];
            }
            forward_kinematics(t, order, xr_rig);
            // The XR rig hangs under an XRNode3D at the root joint's pose. The Root bone itself is no
            // performer bone: XRBodyModifier3D leaves it at identity, the retargeter at its rest.
            for (int b = 1; b < t.size(); ++b) {
                const glm::quat world = xr.rotation[xr_joint::Root] * xr_rig.global[size_t(b)].rotation;
                max_error = std::max(max_error, angle_deg(world, out.global[size_t(b)].rotation));
            }
        }
        MESSAGE("XR joints vs retargeter, "
                << (kind == SkeletonKind::AxisStudio ? "Axis Studio" : "Axis Neuron")
                << ": max bone world rotation error " << max_error << " deg");
        CHECK(max_error < 0.01f);
    }
}

TEST_CASE("xr body map: the root is the hips on the floor, turned with the hips' heading") {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    XrBodyMap map;
    REQUIRE(map.setup(s, identity_reference()));
    SourcePose p = SourcePose::rest(s);
    p.local_position[0] = glm::vec3(0.4f, 0.8f, -1.2f);
    const glm::quat yaw = glm::angleAxis(glm::radians(70.0f), glm::vec3(0, 1, 0));
    p.local_rotation[0] = yaw;
    forward_kinematics(s, p);
    XrBodyPose xr;
    map.convert(p, xr);
    CHECK(glm::length(xr.position[xr_joint::Root] - glm::vec3(0.4f, 0, -1.2f)) < 1e-6f);
    CHECK(angle_deg(xr.rotation[xr_joint::Root], yaw) < 1e-3f);
    // Bowing, leaning back and lying face down keep the heading; a side lean too.
    for (glm::quat tilt : {glm::angleAxis(glm::radians(85.0f), glm::vec3(1, 0, 0)),
                           glm::angleAxis(glm::radians(-60.0f), glm::vec3(1, 0, 0)),
                           glm::angleAxis(glm::radians(90.0f), glm::vec3(1, 0, 0)),
                           glm::angleAxis(glm::radians(40.0f), glm::vec3(0, 0, 1))}) {
        CHECK(angle_deg(XrBodyMap::heading(yaw * tilt), yaw) < 1e-2f);
    }
    // Lying on the back: the heading is the feet's direction, still a pure yaw.
    const glm::quat h = XrBodyMap::heading(yaw * glm::angleAxis(glm::radians(-90.0f), glm::vec3(1, 0, 0)));
    CHECK(std::fabs(h.x) < 1e-6f);
    CHECK(std::fabs(h.z) < 1e-6f);
}

TEST_CASE("xr body map: convert() does not allocate") {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    XrBodyMap map;
    REQUIRE(map.setup(s, identity_reference()));
    std::mt19937 rng(9);
    const SourcePose p = random_pose(s, rng);
    XrBodyPose xr;
    const uint64_t before = axis::test::allocation_count();
    for (int i = 0; i < 100; ++i) {
        map.convert(p, xr);
    }
    CHECK(axis::test::allocation_count() == before);
}
