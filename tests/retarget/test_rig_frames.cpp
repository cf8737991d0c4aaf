// Retargeting onto rigs whose skeleton space is not the character's: a Blender-style armature
// (rotated 90 degrees about X, scaled 0.01, mixamorig names), a rig facing -Z, a rig with +X along
// its bones and random rolls facing -X, and a rig with extra bones under an armature scaled 100.
// The rigs and poses are the ones the Godot tests import (tests/godot/rigs/make_rigs.py writes
// tests/godot/project/rigs/*.glb and, for these tests, the same rigs as *.rig text).
//
// The criterion, per rig and pose: each mapped bone's world rotation equals the performer's
// world-space delta, expressed in the character's frame, applied to the bone's reference world
// rotation (within 0.5 degrees), and the Hips follow the scaled Hips motion in that frame (1 cm).
#include "core/io/bvh_file.h"
#include "core/retarget/auto_map.h"
#include "core/retarget/bone_mask.h"
#include "retarget/retarget_test_util.h"

#include <doctest/doctest.h>
#include <fstream>
#include <map>
#include <sstream>

using namespace axis;
using namespace axis::test;

namespace {

std::string rigs_dir() {
    std::string here = __FILE__;
    return here.substr(0, here.rfind("tests/retarget/")) + "tests/godot/project/rigs/";
}

struct RigFile {
    std::string name;
    TargetSkeleton target;
    glm::quat frame{1, 0, 0, 0}; // the truth: character frame -> skeleton space
    BoneTransform armature;      // skeleton -> model root
    HumanoidTable humanoid;      // the VRM humanBones table the .glb carries (roles -> bones)
    std::string twin;            // the T-pose twin of a rig whose rest is not a T-pose
};

bool load_rig(const std::string& name, RigFile& rig) {
    std::ifstream in(rigs_dir() + name + ".rig");
    if (!in) {
        return false;
    }
    rig.name = name;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string key;
        s >> key;
        glm::quat q;
        if (key == "frame") {
            s >> q.x >> q.y >> q.z >> q.w;
            rig.frame = q;
        } else if (key == "armature") {
            float sc = 1;
            s >> q.x >> q.y >> q.z >> q.w >> sc;
            rig.armature.rotation = q;
            rig.armature.scale = glm::vec3(sc);
        } else if (key == "bone") {
            std::string bone;
            int parent = -1;
            BoneTransform r;
            s >> bone >> parent >> r.rotation.x >> r.rotation.y >> r.rotation.z >> r.rotation.w >>
                r.position.x >> r.position.y >> r.position.z;
            rig.target.add_bone(bone, parent, r);
        } else if (key == "humanoid") {
            std::string version, role, bone;
            s >> version >> role >> bone;
            rig.humanoid.origin = version == "VRM0" ? "VRM 0.x humanBones" : "VRM 1.0 humanBones";
            rig.humanoid.bones.push_back({role, bone});
        } else if (key == "twin") {
            s >> rig.twin;
        }
    }
    return rig.target.size() > 0;
}

// The rig's rest pose in skeleton space (FK of the rests).
TargetPose rest_pose(const RigFile& rig) {
    return test::rest_pose(rig.target);
}

struct PoseResult {
    float worst_degrees = 0;
    std::string worst_bone;
    float hips_error_m = 0;
};

// Retargets `pose` onto the rig and measures against the criterion above.
PoseResult measure(const RigFile& rig, const SourceSkeleton& source, const BoneMapping& mapping,
                   const Retargeter& rt, const SourcePose& pose) {
    std::vector<int> order;
    REQUIRE(rig.target.processing_order(order));
    const TargetPose rest = rest_pose(rig);
    TargetPose out;
    out.resize(rig.target.size());
    rt.retarget(pose, out);
    // What Skeleton3D shows: FK of the locals we hand over.
    forward_kinematics(rig.target, order, out);
    const SourcePose reference = SourcePose::rest(source);
    const glm::quat c = rig.frame, c_inv = glm::conjugate(rig.frame);
    PoseResult r;
    for (int s = 0; s < kBoneCount; ++s) {
        const int j = mapping.target[size_t(s)];
        if (j < 0) {
            continue;
        }
        const glm::quat delta =
            pose.global_rotation[size_t(s)] * glm::inverse(reference.global_rotation[size_t(s)]);
        const glm::quat want = c * delta * c_inv * rest.global[size_t(j)].rotation;
        const float e = angle_deg(out.global[size_t(j)].rotation, want);
        if (e >= r.worst_degrees) {
            r.worst_degrees = e;
            r.worst_bone = rig.target.names[size_t(j)];
        }
    }
    // Hips: reference + the performer's Hips motion scaled by the height ratio, in the character frame.
    const int hips = mapping.target[0];
    const glm::vec3 up = c * glm::vec3(0, 1, 0);
    const float units_height = glm::dot(up, rest.global[size_t(hips)].position);
    const glm::vec3 motion = pose.global_position[0] - reference.global_position[0];
    const glm::vec3 want =
        rest.global[size_t(hips)].position + c * (motion * (units_height / reference.global_position[0].y));
    r.hips_error_m = glm::length(out.global[size_t(hips)].position - want) * rig.armature.scale.x;
    return r;
}

// The rig with its whole rest pose pitched about the skeleton's X axis at the hips (positive: about -X).
TargetSkeleton pitched(const RigFile& rig, float degrees) {
    TargetSkeleton t = rig.target;
    const int hips = t.find("Hips");
    t.rests[size_t(hips)].rotation =
        glm::angleAxis(glm::radians(degrees), glm::vec3(-1, 0, 0)) * t.rests[size_t(hips)].rotation;
    return t;
}

// Auto-map with the defaults: the file's humanoid table when it has one.
AutoMapResult map_rig(const RigFile& rig, SkeletonKind kind) {
    return auto_map(kind, rig.target, rig.humanoid.bones.empty() ? nullptr : &rig.humanoid);
}

// Every rig whose rest is a T-pose (issue 21's shapes after the first four).
const char* const kRigs[] = {"blender_mixamo", "facing_neg_z", "rolls_ue",  "extras_scaled", "abdomen_scaled",
                             "vrm0_custom",    "vrm1_helpers", "ue_rooted", "a_pose_twin"};

} // namespace

TEST_CASE("rig frames: imported-style rigs follow the performer in the character's frame, every pose") {
    BvhFile poses;
    std::string err;
    REQUIRE_MESSAGE(read_bvh_file(rigs_dir() + "poses.bvh", poses, &err), err);
    std::vector<std::string> pose_names;
    {
        std::ifstream in(rigs_dir() + "poses.txt");
        std::string line;
        while (std::getline(in, line)) {
            if (!line.empty() && line[0] != '#') {
                pose_names.push_back(line);
            }
        }
    }
    REQUIRE(int(pose_names.size()) == poses.frame_count);
    REQUIRE(poses.frame_count >= 10);
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const std::map<std::string, std::string> expected_frame = {
        {"blender_mixamo", "up +Z, forward -Y (armature rotated, scale 0.01)"},
        {"facing_neg_z", "up +Y, forward -Z (faces -Z in the model)"},
        {"rolls_ue", "up +Y, forward -X (faces -X in the model)"},
        {"extras_scaled", "up +Y, forward +Z (scale 100)"},
        {"abdomen_scaled", "up +Y, forward +Z (scale 100)"},
        {"vrm0_custom", "up +Y, forward -Z (faces -Z in the model)"},
        {"vrm1_helpers", "up +Y, forward +Z"},
        {"ue_rooted", "up +Y, forward +Z"},
        {"a_pose_twin", "up +Y, forward +Z"},
    };
    float worst_overall = 0, worst_hips = 0;
    for (const std::string name : kRigs) {
        RigFile rig;
        REQUIRE_MESSAGE(load_rig(name, rig), name);
        const AutoMapResult am = map_rig(rig, source.kind);
        CHECK_MESSAGE(am.mapping.mapped_count() >= 45,
                      name << ": " << am.mapping.mapped_count() << " mapped");
        Retargeter rt;
        rt.set_model_transform(rig.armature);
        REQUIRE_MESSAGE(rt.setup(source, rig.target, am.mapping, &err), err);
        const RigFrame& frame = rt.rig_frame();
        MESSAGE(name << ": " << am.mapping.mapped_count() << " bones mapped, detected frame \""
                     << frame.description << "\", off the truth by " << angle_deg(frame.rotation, rig.frame)
                     << " deg, hips scale " << rt.hips_scale());
        CHECK(frame.description == expected_frame.at(name));
        CHECK(angle_deg(frame.rotation, rig.frame) < 0.01f);
        CHECK(rt.hips_scale() == doctest::Approx(1.1f).epsilon(1e-3));
        for (int row = 0; row < poses.frame_count; ++row) {
            SourcePose pose;
            REQUIRE(pose_from_bvh_row(source, poses, row, pose));
            const PoseResult r = measure(rig, source, am.mapping, rt, pose);
            MESSAGE(name << " / " << pose_names[size_t(row)] << ": worst bone " << r.worst_degrees << " deg ("
                         << r.worst_bone << "), hips " << r.hips_error_m * 100 << " cm");
            CHECK(r.worst_degrees < 0.5f);
            CHECK(r.hips_error_m < 0.01f);
            worst_overall = std::max(worst_overall, r.worst_degrees);
            worst_hips = std::max(worst_hips, r.hips_error_m);
        }
    }
    MESSAGE("all rigs and poses: worst bone " << worst_overall << " deg, worst hips " << worst_hips * 100
                                              << " cm");
}

TEST_CASE("rig frames: the raw skeleton space turns a Blender armature's motion about the wrong axis") {
    RigFile rig;
    REQUIRE(load_rig("blender_mixamo", rig));
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const AutoMapResult am = auto_map(source.kind, rig.target);
    Retargeter rt;
    rt.set_model_transform(rig.armature);
    REQUIRE(rt.setup(source, rig.target, am.mapping));
    RetargetSettings st;
    st.rig_frame = RigFrameMode::Skeleton; // what the retargeter did before rig frames
    rt.set_settings(st);
    CHECK(rt.rig_frame().description == "up +Y, forward +Z (raw skeleton space, scale 0.01)");
    SourcePose up = SourcePose::rest(source);
    up.local_rotation[size_t(find_bone(source.kind, "LeftArm"))] =
        glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
    forward_kinematics(source, up);
    const PoseResult wrong = measure(rig, source, am.mapping, rt, up);
    MESSAGE("raw skeleton space, left arm raised: worst bone " << wrong.worst_degrees << " deg");
    CHECK(wrong.worst_degrees > 45);
    // The model root's axes (an override) and the rest pose as it is agree with the detection here.
    for (RigFrameMode mode : {RigFrameMode::ModelRoot, RigFrameMode::RestPose, RigFrameMode::Auto}) {
        st.rig_frame = mode;
        rt.set_settings(st);
        CHECK(angle_deg(rt.rig_frame().rotation, rig.frame) < 0.01f);
        CHECK(measure(rig, source, am.mapping, rt, up).worst_degrees < 0.5f);
    }
    st.rig_frame = RigFrameMode::ModelRoot;
    rt.set_settings(st);
    CHECK(rt.rig_frame().description == "up +Z, forward -Y (model root axes, armature rotated, scale 0.01)");
    // facing_yaw stays an offset on top of the detected frame: 90 degrees turns the character left.
    st.rig_frame = RigFrameMode::Auto;
    st.target_facing_yaw_degrees = 90;
    rt.set_settings(st);
    RigFile turned = rig;
    turned.frame = rig.frame * glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
    CHECK(measure(turned, source, am.mapping, rt, up).worst_degrees < 0.5f);
}

TEST_CASE(
    "rig frames: a rest pose that leans is squared to the model's axes; without landmarks, model axes") {
    RigFile rig;
    REQUIRE(load_rig("facing_neg_z", rig));
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const TargetSkeleton leaning = pitched(rig, 12); // leaning forward (its forward is -Z)
    AutoMapResult am = auto_map(source.kind, leaning);
    Retargeter rt;
    REQUIRE(rt.setup(source, leaning, am.mapping));
    CHECK(angle_deg(rt.rig_frame().rotation, rig.frame) < 0.01f);
    RetargetSettings st;
    st.rig_frame = RigFrameMode::RestPose; // as it is: tilted by the lean
    rt.set_settings(st);
    const float tilt = angle_deg(rt.rig_frame().rotation, rig.frame);
    MESSAGE("rest pose frame of a rig leaning 12 deg: " << rt.rig_frame().description << ", " << tilt
                                                        << " deg");
    CHECK(tilt > 5);
    // No Head mapped: the frame falls back to the model root's axes and says so.
    am.mapping.target[size_t(find_bone(source.kind, "Head"))] = -1;
    am.mapping.target[size_t(find_bone(source.kind, "Neck"))] = -1;
    am.mapping.target[size_t(find_bone(source.kind, "Spine2"))] = -1;
    am.mapping.target[size_t(find_bone(source.kind, "Spine1"))] = -1;
    REQUIRE(rt.setup(source, leaning, am.mapping));
    CHECK_FALSE(rt.rig_frame().from_rest_pose);
    CHECK(rt.rig_frame().description.find("not mapped") != std::string::npos);
}

TEST_CASE("rig frames: a real Axis Neuron frame (shared data) on every rig" *
          doctest::skip(test::shared_data_absent("rig frames on a real Axis Neuron frame"))) {
    BvhFile f;
    std::string err;
    REQUIRE_MESSAGE(read_bvh_file(shared_data_dir() + "/axis_neuron_sample_motion.bvh", f, &err), err);
    SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisNeuron);
    REQUIRE(source.set_from_bvh(f, &err));
    for (const std::string name : kRigs) {
        RigFile rig;
        REQUIRE(load_rig(name, rig));
        const AutoMapResult am = map_rig(rig, source.kind);
        Retargeter rt;
        rt.set_model_transform(rig.armature);
        REQUIRE(rt.setup(source, rig.target, am.mapping));
        for (int row = 0; row < f.frame_count; ++row) {
            SourcePose pose;
            REQUIRE(pose_from_bvh_row(source, f, row, pose));
            const PoseResult r = measure(rig, source, am.mapping, rt, pose);
            MESSAGE(name << " / Axis Neuron sample row " << row << ": worst bone " << r.worst_degrees
                         << " deg (" << r.worst_bone << "), hips " << r.hips_error_m * 100 << " cm");
            CHECK(r.worst_degrees < 0.5f);
            CHECK(r.hips_error_m < 0.01f);
        }
    }
}

TEST_CASE("rig frames: undriven bones keep a given pose (an animation); driven bones below them stay right") {
    RigFile rig;
    REQUIRE(load_rig("extras_scaled", rig));
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const AutoMapResult am = auto_map(source.kind, rig.target);
    for (const char* unmapped : {"Tail", "LeftUpperArmTwist", "LeftEye", "Root", "Jaw"}) {
        CHECK_MESSAGE(am.mapping.source_of(rig.target.find(unmapped)) < 0, unmapped);
    }
    Retargeter rt;
    rt.set_model_transform(rig.armature);
    REQUIRE(rt.setup(source, rig.target, am.mapping));
    RetargetSettings st;
    st.enabled_groups = kGroupAll & ~uint32_t(kGroupLeftHand);
    rt.set_settings(st);
    const int tail = rig.target.find("Tail"), twist = rig.target.find("LeftUpperArmTwist"),
              finger = rig.target.find("LeftIndexProximal"), lower = rig.target.find("LeftLowerArm");
    CHECK_FALSE(rt.drives_rotation(tail));
    CHECK_FALSE(rt.drives_rotation(finger));
    CHECK(rt.drives_rotation(lower));
    std::mt19937 rng(12);
    const SourcePose pose = random_pose(source, rng);
    // The rig's current pose: its rest, with an animation on the tail, the twist bone and a finger.
    TargetPose out;
    out.resize(rig.target.size());
    out.local = rig.target.rests;
    const glm::quat animated = glm::angleAxis(0.8f, glm::normalize(glm::vec3(1, 2, 3)));
    for (int b : {tail, twist, finger}) {
        out.local[size_t(b)].rotation = animated;
    }
    rt.retarget(pose, out, UndrivenBones::Given);
    for (int b : {tail, twist, finger}) {
        CHECK(angle_deg(out.local[size_t(b)].rotation, animated) < 1e-4f);
    }
    // Below the animated twist bone, LeftLowerArm still has the performer's world rotation.
    std::vector<int> order;
    REQUIRE(rig.target.processing_order(order));
    const TargetPose rest = rest_pose(rig);
    forward_kinematics(rig.target, order, out);
    const glm::quat want = rig.frame * pose.global_rotation[size_t(find_bone(source.kind, "LeftForeArm"))] *
                           glm::conjugate(rig.frame) * rest.global[size_t(lower)].rotation;
    CHECK(angle_deg(out.global[size_t(lower)].rotation, want) < 0.01f);
    // Reference instead: the undriven bones go back to the rest.
    rt.retarget(pose, out, UndrivenBones::Reference);
    CHECK(angle_deg(out.local[size_t(tail)].rotation, rig.target.rests[size_t(tail)].rotation) < 1e-4f);
}

TEST_CASE("rig frames: retarget(Given) reads only what given_reads() names") {
    // The modifier reads a live rig's pose back from Godot every frame; it reads only the parts
    // given_reads() names. Garbage in every other part must not change what retarget() drives.
    RigFile rig;
    REQUIRE(load_rig("extras_scaled", rig));
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const AutoMapResult am = auto_map(source.kind, rig.target);
    const int n = rig.target.size();
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> u(-1, 1);
    auto random_local = [&](const BoneTransform& rest) {
        BoneTransform t = rest;
        t.rotation = random_rotation(rng, 40) * rest.rotation;
        t.position = rest.position + glm::vec3(u(rng), u(rng), u(rng)) * 0.05f;
        t.scale = glm::vec3(1.0f + 0.2f * u(rng));
        return t;
    };
    for (int variant = 0; variant < 3; ++variant) {
        CAPTURE(variant);
        Retargeter rt;
        rt.set_model_transform(rig.armature);
        REQUIRE(rt.setup(source, rig.target, am.mapping));
        RetargetSettings st;
        st.root_motion = variant == 1;
        st.hips_translation = HipsTranslation::On;
        if (variant == 2) {
            st.enabled_groups = kGroupLeftHand | kGroupRightHand; // fingers only
        }
        rt.set_settings(st);
        const std::vector<uint8_t>& reads = rt.given_reads();
        REQUIRE(int(reads.size()) == n);
        int nothing = 0;
        for (uint8_t r : reads) {
            nothing += r == Retargeter::kGivenNothing;
        }
        MESSAGE("variant " << variant << ": " << nothing << " of " << n << " bones need not be read");
        CHECK(nothing > (variant == 2 ? n / 3 : n / 2));
        const int root = rig.target.find("Root");
        // The Root bone is above Hips: with the Hips position driven, its whole transform counts,
        // unless root motion computes its rotation.
        CHECK(reads[size_t(root)] == (variant == 1   ? Retargeter::kGivenPositionScale
                                      : variant == 0 ? Retargeter::kGivenTransform
                                                     : Retargeter::kGivenRotation));
        // Bones left to the animation with driven bones below them count by their rotation; the
        // tail has nothing driven below it.
        CHECK(reads[size_t(rig.target.find("Spine"))] ==
              (variant == 2 ? Retargeter::kGivenRotation : Retargeter::kGivenNothing));
        CHECK(reads[size_t(rig.target.find("Tail"))] == Retargeter::kGivenNothing);
        for (int trial = 0; trial < 4; ++trial) {
            const SourcePose pose = random_pose(source, rng);
            TargetPose full, sparse;
            full.resize(n);
            sparse.resize(n);
            for (int b = 0; b < n; ++b) {
                full.local[size_t(b)] = random_local(rig.target.rests[size_t(b)]);
                sparse.local[size_t(b)] = random_local(rig.target.rests[size_t(b)]); // garbage
                if (reads[size_t(b)] & Retargeter::kGivenRotation) {
                    sparse.local[size_t(b)].rotation = full.local[size_t(b)].rotation;
                }
                if (reads[size_t(b)] & Retargeter::kGivenPositionScale) {
                    sparse.local[size_t(b)].position = full.local[size_t(b)].position;
                    sparse.local[size_t(b)].scale = full.local[size_t(b)].scale;
                }
            }
            rt.retarget(pose, full, UndrivenBones::Given);
            rt.retarget(pose, sparse, UndrivenBones::Given);
            for (int b = 0; b < n; ++b) {
                CAPTURE(rig.target.names[size_t(b)]);
                if (rt.drives_rotation(b)) {
                    CHECK(angle_deg(full.local[size_t(b)].rotation, sparse.local[size_t(b)].rotation) <
                          1e-3f);
                }
                if (rt.drives_rotation(b) && rt.drives_position(b)) {
                    CHECK(glm::length(full.local[size_t(b)].position - sparse.local[size_t(b)].position) <
                          1e-4f);
                }
            }
        }
    }
}

TEST_CASE("rig frames: a rest pose that is not upright falls back to the model root's axes") {
    RigFile rig;
    REQUIRE(load_rig("facing_neg_z", rig));
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const TargetSkeleton lying = pitched(rig, -50);
    const AutoMapResult am = auto_map(source.kind, lying);
    Retargeter rt;
    REQUIRE(rt.setup(source, lying, am.mapping));
    MESSAGE("rest pose tilted 50 deg: " << rt.rig_frame().description);
    CHECK_FALSE(rt.rig_frame().from_rest_pose);
    CHECK(angle_deg(rt.rig_frame().rotation, glm::quat(1, 0, 0, 0)) < 1e-4f);
    CHECK(rt.rig_frame().description.find("not upright") != std::string::npos);
}

namespace {

// The rows of poses.bvh as source poses.
std::vector<SourcePose> test_poses(const SourceSkeleton& source) {
    BvhFile poses;
    std::string err;
    REQUIRE_MESSAGE(read_bvh_file(rigs_dir() + "poses.bvh", poses, &err), err);
    std::vector<SourcePose> out(size_t(poses.frame_count));
    for (int row = 0; row < poses.frame_count; ++row) {
        REQUIRE(pose_from_bvh_row(source, poses, row, out[size_t(row)]));
    }
    return out;
}

// Limb segments (issue 21): upper arm, forearm, hand, thigh, shin, finger bones. Each is measured
// from its joint to the next Axis joint down the chain that is mapped (the middle finger for a hand,
// the tip child for a finger's last bone).
std::vector<std::pair<int, int>> limb_segments(const TargetSkeleton& t, const BoneMapping& m,
                                               SkeletonKind kind) {
    std::vector<std::pair<int, int>> out;
    auto mapped = [&](const std::string& name) {
        const int s = find_bone(kind, name);
        return s >= 0 ? m.target[size_t(s)] : -1;
    };
    auto add = [&](int a, int b) {
        if (a >= 0 && b >= 0) {
            out.push_back({a, b});
        }
    };
    for (const std::string side : {"Left", "Right"}) {
        add(mapped(side + "Arm"), mapped(side + "ForeArm"));
        add(mapped(side + "ForeArm"), mapped(side + "Hand"));
        add(mapped(side + "Hand"), mapped(side + "HandMiddle1"));
        add(mapped(side + "UpLeg"), mapped(side + "Leg"));
        add(mapped(side + "Leg"), mapped(side + "Foot"));
        for (const std::string f : {"Thumb", "Index", "Middle", "Ring", "Pinky"}) {
            for (int k = 1; k <= 3; ++k) {
                const int a = mapped(side + "Hand" + f + std::to_string(k));
                int b = k < 3 ? mapped(side + "Hand" + f + std::to_string(k + 1)) : -1;
                for (int c = 0; c < t.size() && k == 3 && b < 0; ++c) {
                    b = a >= 0 && t.parents[size_t(c)] == a ? c : -1;
                }
                add(a, b);
            }
        }
    }
    return out;
}

// The world direction (character frame) of each segment in a pose.
std::vector<glm::vec3> segment_directions(const RigFile& rig,
                                          const std::vector<std::pair<int, int>>& segments,
                                          const TargetPose& pose) {
    std::vector<glm::vec3> out;
    for (auto [a, b] : segments) {
        out.push_back(glm::conjugate(rig.frame) *
                      glm::normalize(pose.global[size_t(b)].position - pose.global[size_t(a)].position));
    }
    return out;
}

float angle_between_deg(const glm::vec3& a, const glm::vec3& b) {
    return glm::degrees(std::acos(glm::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f)));
}

} // namespace

TEST_CASE("rig shapes (issue 21): Axis bones mapped with defaults, and how") {
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    // 50 = 59 Axis bones less Neck1 and the eight InHand metacarpals, which these rigs lack.
    const std::map<std::string, int> expected = {
        {"abdomen_scaled", 50}, {"vrm0_custom", 50}, {"vrm1_helpers", 50},    {"ue_rooted", 50},
        {"a_pose", 50},         {"a_pose_twin", 50}, {"arms_down_mixamo", 50}};
    for (const auto& [name, count] : expected) {
        RigFile rig;
        REQUIRE_MESSAGE(load_rig(name, rig), name);
        const AutoMapResult am = map_rig(rig, source.kind);
        MESSAGE(name << ": " << am.mapping.mapped_count() << " Axis bones mapped (" << am.from_table
                     << " from the humanoid table, " << am.by_name << " by name, " << am.by_structure
                     << " by structure)");
        CHECK_MESSAGE(am.mapping.mapped_count() == count, name);
        CHECK(int(am.decisions.size()) == kBoneCount);
        for (const AutoMapDecision& d : am.decisions) {
            CHECK_MESSAGE(!d.why.empty(), name << " " << bone_table(source.kind).names[size_t(d.source)]);
            CHECK((d.target >= 0) == (d.how != AutoMapHow::LeftOut));
        }
        if (!rig.humanoid.bones.empty()) {
            CHECK(am.from_table == count);
            CHECK(am.table_origin == rig.humanoid.origin);
            // Without the table, the names alone (VRM 0.x's tummy, f2a.l) give much less.
            const AutoMapResult names_only = auto_map(source.kind, rig.target);
            MESSAGE(name << " without its humanoid table: " << names_only.mapping.mapped_count()
                         << " mapped");
            if (name == "vrm0_custom") {
                CHECK(names_only.mapping.mapped_count() < 30);
            }
        }
    }
    // The Abdomen / Torso / Chest rig: the spine by structure, the fingers' 2-4 as phalanges 1-3,
    // the _end leaves as tips.
    RigFile rig;
    REQUIRE(load_rig("abdomen_scaled", rig));
    const AutoMapResult am = map_rig(rig, source.kind);
    auto target_of = [&](const char* axis_name) {
        const int t = am.mapping.target[size_t(find_bone(source.kind, axis_name))];
        return t >= 0 ? rig.target.names[size_t(t)] : std::string();
    };
    CHECK(target_of("Spine") == "Abdomen");
    CHECK(target_of("Spine1") == "Torso");
    CHECK(target_of("Spine2") == "Chest");
    CHECK(target_of("LeftHandIndex1") == "Index2.L");
    CHECK(target_of("LeftHandIndex3") == "Index4.L");
    CHECK(target_of("RightHandThumb3") == "Thumb4.R");
    CHECK(target_of("LeftInHandIndex").empty());
    CHECK(am.decisions[size_t(find_bone(source.kind, "Spine"))].how == AutoMapHow::Structure);
    CHECK(am.decisions[size_t(find_bone(source.kind, "LeftHandIndex1"))].how == AutoMapHow::Structure);
    bool tip_noted = false;
    for (const auto& [t, why] : am.target_notes) {
        tip_noted |= rig.target.names[size_t(t)] == "Index4.L_end" && why.find("tip") != std::string::npos;
    }
    CHECK(tip_noted);
}

TEST_CASE(
    "automatic T-pose (issue 21): A-pose and arms-down rigs match their T-pose twins within 3 degrees") {
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const std::vector<SourcePose> poses = test_poses(source);
    REQUIRE(poses.size() >= 20);
    const std::map<std::string, std::string> expected_reference = {
        {"a_pose", "automatic T-pose (rest is an A-pose, arms 56\u00b0 down)"},
        {"arms_down_mixamo", "automatic T-pose (rest is arms down 79\u00b0)"}};
    for (const auto& [name, description] : expected_reference) {
        RigFile rig, twin;
        REQUIRE(load_rig(name, rig));
        REQUIRE(load_rig(rig.twin, twin));
        const AutoMapResult am = map_rig(rig, source.kind), twin_am = map_rig(twin, source.kind);
        Retargeter rt, twin_rt;
        rt.set_model_transform(rig.armature);
        twin_rt.set_model_transform(twin.armature);
        REQUIRE(rt.setup(source, rig.target, am.mapping));
        REQUIRE(twin_rt.setup(source, twin.target, twin_am.mapping));
        MESSAGE(name << ": reference " << rt.reference_description() << "; twin " << rig.twin << ": "
                     << twin_rt.reference_description());
        CHECK(rt.reference_description() == description);
        CHECK(rt.uses_automatic_t_pose());
        CHECK_FALSE(twin_rt.uses_automatic_t_pose());
        CHECK(twin_rt.t_pose_reference().rest_is_t_pose);
        const auto segments = limb_segments(rig.target, am.mapping, source.kind);
        const auto twin_segments = limb_segments(twin.target, twin_am.mapping, source.kind);
        REQUIRE(segments.size() == twin_segments.size());
        CHECK(segments.size() >= 40);
        std::vector<int> order, twin_order;
        REQUIRE(rig.target.processing_order(order));
        REQUIRE(twin.target.processing_order(twin_order));
        TargetPose out, twin_out;
        out.resize(rig.target.size());
        twin_out.resize(twin.target.size());
        // The worst segment off the twin's over every pose.
        auto worst_off_twin = [&] {
            float worst = 0;
            for (size_t row = 0; row < poses.size(); ++row) {
                rt.retarget(poses[row], out);
                twin_rt.retarget(poses[row], twin_out);
                const auto d = segment_directions(rig, segments, out);
                const auto e = segment_directions(twin, twin_segments, twin_out);
                for (size_t k = 0; k < d.size(); ++k) {
                    worst = std::max(worst, angle_between_deg(d[k], e[k]));
                }
            }
            return worst;
        };
        const float worst = worst_off_twin();
        // Control: the rest as the reference leaves the arms where the A-pose has them.
        RetargetSettings rest;
        rest.reference = ReferencePose::Rest;
        rt.set_settings(rest);
        CHECK(rt.reference_description().rfind("rest (chosen; rest is ", 0) == 0);
        const float worst_rest = worst_off_twin();
        MESSAGE(name << ": worst limb segment off its twin's over " << poses.size() << " poses: " << worst
                     << " deg with the automatic T-pose, " << worst_rest
                     << " deg with the rest as reference");
        CHECK(worst < 3.0f);
        CHECK(worst_rest > 40.0f);
    }
}

TEST_CASE("automatic T-pose: a swing per bone (roll kept), nothing on a T-pose, calibration on top") {
    const SourceSkeleton source = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    RigFile rig;
    REQUIRE(load_rig("a_pose", rig));
    const AutoMapResult am = map_rig(rig, source.kind);
    Retargeter rt;
    REQUIRE(rt.setup(source, rig.target, am.mapping));
    const TPoseReference& tp = rt.t_pose_reference();
    CHECK(tp.measured);
    CHECK_FALSE(tp.rest_is_t_pose);
    CHECK(tp.arms_down_degrees == doctest::Approx(56).epsilon(0.01));
    // The reference feeds the one mechanism: the calibration's rig pose.
    REQUIRE(rt.calibration().target_local.size() == tp.local.size());
    const TargetPose rest = rest_pose(rig);
    TargetPose ref;
    ref.resize(rig.target.size());
    ref.local = rt.calibration().target_local;
    std::vector<int> order;
    REQUIRE(rig.target.processing_order(order));
    forward_kinematics(rig.target, order, ref);
    // The upper arm (its shoulder keeps its rest): its reference is its rest turned by the
    // shortest rotation onto the character's left; its own axis (roll) is unchanged.
    const int arm = am.mapping.target[size_t(find_bone(source.kind, "LeftArm"))];
    const int fore = am.mapping.target[size_t(find_bone(source.kind, "LeftForeArm"))];
    const glm::vec3 from =
        glm::normalize(rest.global[size_t(fore)].position - rest.global[size_t(arm)].position);
    const glm::vec3 to = glm::normalize(ref.global[size_t(fore)].position - ref.global[size_t(arm)].position);
    CHECK(angle_between_deg(to, glm::conjugate(rig.frame) * glm::vec3(1, 0, 0)) < 0.01f);
    const glm::vec3 axis = glm::normalize(glm::cross(from, to));
    const glm::quat swing = glm::angleAxis(glm::radians(angle_between_deg(from, to)), axis);
    CHECK(angle_deg(ref.global[size_t(arm)].rotation, swing * rest.global[size_t(arm)].rotation) < 0.01f);
    // Hips, shoulders and feet keep their rest.
    for (const char* kept : {"Hips", "LeftShoulder", "LeftFoot", "Head"}) {
        const int j = am.mapping.target[size_t(find_bone(source.kind, kept))];
        CHECK_MESSAGE(angle_deg(ref.local[size_t(j)].rotation, rig.target.rests[size_t(j)].rotation) < 1e-4f,
                      kept);
    }

    // Forced on a T-pose rig, it changes (almost) nothing.
    RigFile twin;
    REQUIRE(load_rig("a_pose_twin", twin));
    Retargeter forced;
    REQUIRE(forced.setup(source, twin.target, map_rig(twin, source.kind).mapping));
    RetargetSettings st;
    st.reference = ReferencePose::Automatic;
    forced.set_settings(st);
    CHECK(forced.uses_automatic_t_pose());
    for (int j = 0; j < twin.target.size(); ++j) {
        CHECK(angle_deg(forced.calibration().target_local[size_t(j)].rotation,
                        twin.target.rests[size_t(j)].rotation) < 0.05f);
    }

    // Calibrate with the rig at its rest: the performer's pose is taken, the automatic T-pose stays.
    SourcePose performer = SourcePose::rest(source);
    performer.local_rotation[size_t(find_bone(source.kind, "LeftArm"))] =
        glm::angleAxis(glm::radians(-8.0f), glm::vec3(0, 0, 1));
    forward_kinematics(source, performer);
    TargetPose at_rest = rest;
    rt.calibrate_performer(performer, at_rest);
    CHECK(rt.uses_automatic_t_pose());
    CHECK(rt.reference_description().rfind("automatic T-pose", 0) == 0);
    TargetPose out;
    out.resize(rig.target.size());
    rt.retarget(performer, out);
    CHECK(angle_deg(out.global[size_t(arm)].rotation, ref.global[size_t(arm)].rotation) < 0.01f);
    // Stored, the rig's part stays out: the default reference comes back with it.
    CHECK_FALSE(rt.has_calibrated_target());
    Calibration stored = rt.calibration();
    stored.target_local.clear();
    std::vector<float> floats;
    stored.to_floats(floats);
    Calibration loaded;
    REQUIRE(loaded.from_floats(floats.data(), floats.size()));
    Retargeter reloaded;
    REQUIRE(reloaded.setup(source, rig.target, am.mapping));
    REQUIRE(reloaded.set_calibration(loaded));
    CHECK(reloaded.uses_automatic_t_pose());
    reloaded.retarget(performer, out);
    CHECK(angle_deg(out.global[size_t(arm)].rotation, ref.global[size_t(arm)].rotation) < 0.01f);
    // Posed by hand ("Rig pose as reference" or Calibrate on a posed rig): that pose is the reference.
    TargetPose posed = ref;
    rt.calibrate_performer(performer, posed);
    CHECK_FALSE(rt.uses_automatic_t_pose());
    CHECK(rt.reference_description() == "calibrated");
}
