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

const char* const kRigs[] = {"blender_mixamo", "facing_neg_z", "rolls_ue", "extras_scaled"};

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
    };
    float worst_overall = 0, worst_hips = 0;
    for (const std::string name : kRigs) {
        RigFile rig;
        REQUIRE_MESSAGE(load_rig(name, rig), name);
        const AutoMapResult am = auto_map(source.kind, rig.target);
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
        const AutoMapResult am = auto_map(source.kind, rig.target);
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
