// Retargeting maths, checked numerically: identity, rest independence, calibration, folding, hips
// and root motion, mirror, masks, facing, and no allocation per frame.
#include "core/retarget/auto_map.h"
#include "core/retarget/bone_mask.h"
#include "retarget/retarget_test_util.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>

using namespace axis;
using namespace axis::test;

namespace {

BoneMapping identity_mapping(const TargetSkeleton& t, SkeletonKind kind) {
    BoneMapping m;
    for (int i = 0; i < kBoneCount; ++i) {
        m.set(i, bone_table(kind).names[size_t(i)], t);
    }
    return m;
}

int bone(const char* name) {
    return find_bone(SkeletonKind::AxisStudio, name);
}

// The first child of a source bone, or -1.
int first_child(const SourceSkeleton& s, int b) {
    for (int i = 0; i < kBoneCount; ++i) {
        if (s.parents[size_t(i)] == b) {
            return i;
        }
    }
    return -1;
}

} // namespace

TEST_CASE("retarget: onto a copy of the source skeleton reproduces the source pose") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TargetSkeleton t = copy_of_source(s);
    Retargeter rt;
    std::string err;
    REQUIRE(rt.setup(s, t, identity_mapping(t, s.kind), &err));
    CHECK(rt.hips_scale() == doctest::Approx(1.0f));
    std::mt19937 rng(1);
    TargetPose out;
    out.resize(t.size());
    float max_rot = 0, max_pos = 0;
    for (int trial = 0; trial < 20; ++trial) {
        SourcePose p = random_pose(s, rng);
        rt.retarget(p, out);
        for (int b = 0; b < kBoneCount; ++b) {
            max_rot =
                std::max(max_rot, angle_deg(out.local[size_t(b)].rotation, p.local_rotation[size_t(b)]));
            max_pos =
                std::max(max_pos, glm::length(out.global[size_t(b)].position - p.global_position[size_t(b)]));
            max_pos =
                std::max(max_pos, glm::length(out.local[size_t(b)].position - p.local_position[size_t(b)]));
        }
    }
    MESSAGE("identity: max local rotation error " << max_rot << " deg, max position error " << max_pos
                                                  << " m");
    CHECK(max_rot < 1e-3f);
    CHECK(max_pos < 1e-5f);
}

TEST_CASE("retarget: any rest orientation (random rest rotation on every bone) gives the same world motion") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    std::mt19937 rng(7);
    std::array<glm::quat, kBoneCount> rests;
    for (auto& q : rests) {
        q = random_rotation(rng);
    }
    TargetSkeleton t = copy_of_source(s, &rests);
    Retargeter rt;
    REQUIRE(rt.setup(s, t, identity_mapping(t, s.kind)));
    const TargetPose rest = rest_pose(t);
    std::vector<int> order;
    REQUIRE(t.processing_order(order));
    TargetPose out;
    out.resize(t.size());
    float max_pos = 0, max_dir = 0, max_rot = 0;
    for (int trial = 0; trial < 50; ++trial) {
        SourcePose p = random_pose(s, rng, 90);
        rt.retarget(p, out);
        // The skeleton a Godot user sees: FK of the local poses we hand over.
        TargetPose fk = out;
        forward_kinematics(t, order, fk);
        for (int b = 0; b < kBoneCount; ++b) {
            max_pos =
                std::max(max_pos, glm::length(fk.global[size_t(b)].position - p.global_position[size_t(b)]));
            int c = first_child(s, b);
            if (c >= 0) {
                glm::vec3 dt = glm::normalize(fk.global[size_t(c)].position - fk.global[size_t(b)].position);
                glm::vec3 ds = glm::normalize(p.global_position[size_t(c)] - p.global_position[size_t(b)]);
                // atan2 of cross and dot: acos cannot resolve small angles in float.
                max_dir = std::max(
                    max_dir, glm::degrees(std::atan2(glm::length(glm::cross(dt, ds)), glm::dot(dt, ds))));
            }
            // World rotation relative to the bone's rest equals the source's world rotation.
            glm::quat delta = fk.global[size_t(b)].rotation * glm::inverse(rest.global[size_t(b)].rotation);
            max_rot = std::max(max_rot, angle_deg(delta, p.global_rotation[size_t(b)]));
        }
    }
    MESSAGE("rest independence: max joint position error " << max_pos << " m, bone direction " << max_dir
                                                           << " deg, world rotation delta " << max_rot
                                                           << " deg");
    CHECK(max_pos < 1e-4f);
    CHECK(max_dir < 0.01f);
    CHECK(max_rot < 0.01f);
}

TEST_CASE("retarget: an A-pose rig calibrated against a T-pose shows a raised arm as a raised arm") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    std::array<glm::quat, kBoneCount> rests;
    rests.fill(glm::quat(1, 0, 0, 0));
    // A-pose: both upper arms 45 degrees down from horizontal in the rest.
    rests[size_t(bone("LeftArm"))] = glm::angleAxis(glm::radians(-45.0f), glm::vec3(0, 0, 1));
    rests[size_t(bone("RightArm"))] = glm::angleAxis(glm::radians(45.0f), glm::vec3(0, 0, 1));
    TargetSkeleton t;
    {
        // Joint positions follow the A-pose rest: children keep their offsets along the rotated arm.
        TargetSkeleton flat = copy_of_source(s);
        for (int i = 0; i < kBoneCount; ++i) {
            BoneTransform r = flat.rests[size_t(i)];
            r.rotation = rests[size_t(i)];
            t.add_bone(flat.names[size_t(i)], flat.parents[size_t(i)], r);
        }
    }
    Retargeter rt;
    REQUIRE(rt.setup(s, t, identity_mapping(t, s.kind)));
    // The rest as the reference (by default an A-pose gets the automatic T-pose, below).
    RetargetSettings rest_reference;
    rest_reference.reference = ReferencePose::Rest;
    rt.set_settings(rest_reference);
    std::vector<int> order;
    REQUIRE(t.processing_order(order));
    const int la = bone("LeftArm"), lf = bone("LeftForeArm"), ra = bone("RightArm"),
              rf = bone("RightForeArm");

    SourcePose raised = SourcePose::rest(s);
    raised.local_rotation[size_t(la)] = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
    raised.local_rotation[size_t(ra)] = glm::angleAxis(glm::radians(-90.0f), glm::vec3(0, 0, 1));
    forward_kinematics(s, raised);

    TargetPose out;
    out.resize(t.size());
    auto arm_dir = [&](int a, int f) {
        return glm::normalize(out.global[size_t(f)].position - out.global[size_t(a)].position);
    };

    // Uncalibrated (rest == T-pose assumed): the arm ends 45 degrees above horizontal, not up.
    rt.retarget(raised, out);
    CHECK(arm_dir(la, lf).y == doctest::Approx(std::sqrt(0.5f)).epsilon(1e-4));

    // The user poses the rig into a T-pose and presses Calibrate while the performer stands in a T-pose.
    TargetPose tpose;
    tpose.resize(t.size());
    tpose.local = t.rests;
    tpose.local[size_t(la)].rotation = glm::quat(1, 0, 0, 0);
    tpose.local[size_t(ra)].rotation = glm::quat(1, 0, 0, 0);
    forward_kinematics(t, order, tpose);
    rt.calibrate(SourcePose::rest(s), tpose);
    rt.retarget(raised, out);
    glm::vec3 l = arm_dir(la, lf), r = arm_dir(ra, rf);
    MESSAGE("calibrated A-pose rig, raised arms: left " << l.x << "," << l.y << "," << l.z << " right " << r.x
                                                        << "," << r.y << "," << r.z);
    CHECK(l.y > 0.9999f);
    CHECK(r.y > 0.9999f);

    // Calibration is plain data: through a float array and back gives the same result.
    std::vector<float> data;
    rt.calibration().to_floats(data);
    Calibration c;
    std::string err;
    REQUIRE(c.from_floats(data.data(), data.size(), &err));
    rt.reset_calibration();
    rt.retarget(raised, out);
    CHECK(arm_dir(la, lf).y < 0.8f);
    REQUIRE(rt.set_calibration(c, &err));
    rt.retarget(raised, out);
    CHECK(arm_dir(la, lf).y > 0.9999f);
    CHECK_FALSE(c.from_floats(data.data(), data.size() - 1, &err));

    // The rig alone (performer reference left at the T-pose) gives the same as calibrating both.
    rt.reset_calibration();
    rt.calibrate_target(tpose);
    rt.retarget(raised, out);
    CHECK(arm_dir(la, lf).y > 0.9999f);

    // An imperfect performer: the reference T-pose had the left arm 10 degrees low. Holding that
    // pose must show the rig's T-pose exactly.
    SourcePose sloppy = SourcePose::rest(s);
    sloppy.local_rotation[size_t(la)] = glm::angleAxis(glm::radians(-10.0f), glm::vec3(0, 0, 1));
    forward_kinematics(s, sloppy);
    rt.calibrate(sloppy, tpose);
    rt.retarget(sloppy, out);
    CHECK(arm_dir(la, lf).x > 0.9999f);

    // By default, uncalibrated: the rest is an A-pose, the reference the automatic T-pose.
    Retargeter automatic;
    REQUIRE(automatic.setup(s, t, identity_mapping(t, s.kind)));
    CHECK(automatic.uses_automatic_t_pose());
    CHECK(automatic.reference_description() == "automatic T-pose (rest is an A-pose, arms 45\u00b0 down)");
    automatic.retarget(raised, out);
    CHECK(arm_dir(la, lf).y > 0.9999f);
    CHECK(arm_dir(ra, rf).y > 0.9999f);
}

TEST_CASE("retarget: Neck1 and the InHand metacarpals fold into their mapped descendants") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    // A rig without Neck1 and the four InHand bones of each hand, and with odd rests elsewhere.
    TargetSkeleton t;
    std::vector<int> src_to_t(kBoneCount, -1);
    std::mt19937 rng(3);
    std::array<glm::vec3, kBoneCount> rest_global_pos;
    SourcePose rest = SourcePose::rest(s);
    for (int i = 0; i < kBoneCount; ++i) {
        rest_global_pos[size_t(i)] = rest.global_position[size_t(i)];
    }
    std::vector<glm::quat> tglobal;
    for (int i = 0; i < kBoneCount; ++i) {
        std::string name(bone_table(s.kind).names[size_t(i)]);
        if (name == "Neck1" || name.find("InHand") != std::string::npos) {
            continue;
        }
        int p = s.parents[size_t(i)];
        while (p >= 0 && src_to_t[size_t(p)] < 0) {
            p = s.parents[size_t(p)];
        }
        int tp = p < 0 ? -1 : src_to_t[size_t(p)];
        BoneTransform r;
        r.rotation = random_rotation(rng);
        glm::quat pg = tp < 0 ? glm::quat(1, 0, 0, 0) : tglobal[size_t(tp)];
        glm::vec3 ppos = p < 0 ? glm::vec3(0) : rest_global_pos[size_t(p)];
        r.position = glm::inverse(pg) * (rest_global_pos[size_t(i)] - ppos);
        src_to_t[size_t(i)] = t.add_bone(name, tp, r);
        tglobal.push_back(pg * r.rotation);
    }
    AutoMapResult am = auto_map(s.kind, t);
    CHECK(am.mapping.target[size_t(bone("Neck1"))] == -1);
    CHECK(am.mapping.target[size_t(bone("LeftInHandIndex"))] == -1);
    CHECK(am.unmapped_source.size() == 9);
    Retargeter rt;
    REQUIRE(rt.setup(s, t, am.mapping));
    std::vector<int> order;
    REQUIRE(t.processing_order(order));
    TargetPose out;
    out.resize(t.size());
    float max_rot = 0;
    for (int trial = 0; trial < 20; ++trial) {
        SourcePose p = random_pose(s, rng, 70);
        rt.retarget(p, out);
        TargetPose fk = out;
        forward_kinematics(t, order, fk);
        for (const char* n :
             {"Head", "LeftHandIndex1", "LeftHandIndex3", "RightHandPinky1", "RightHandMiddle2"}) {
            int sb = bone(n), tb = t.find(n);
            glm::quat delta = fk.global[size_t(tb)].rotation * glm::inverse(tglobal[size_t(tb)]);
            max_rot = std::max(max_rot, angle_deg(delta, p.global_rotation[size_t(sb)]));
        }
    }
    MESSAGE("folding: max head/finger world orientation error " << max_rot << " deg");
    CHECK(max_rot < 0.01f);
}

TEST_CASE(
    "retarget: hips translation off / on / scaled, locks and floor offset, against hand-computed values") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    // A rig twice the performer's size.
    SourceSkeleton big = s;
    for (auto& o : big.rest_offsets) {
        o *= 2.0f;
    }
    TargetSkeleton t = copy_of_source(big);
    Retargeter rt;
    REQUIRE(rt.setup(s, t, identity_mapping(t, s.kind)));
    CHECK(rt.hips_scale() == doctest::Approx(2.0f).epsilon(1e-6));
    const float h = s.rest_offsets[0].y;
    SourcePose p = SourcePose::rest(s);
    p.local_position[0] = glm::vec3(0.10f, h - 0.05f, 0.20f);
    forward_kinematics(s, p);
    TargetPose out;
    out.resize(t.size());
    auto hips = [&](RetargetSettings st) {
        rt.set_settings(st);
        rt.retarget(p, out);
        return out.global[0].position;
    };
    RetargetSettings st;
    glm::vec3 v = hips(st);
    CHECK(v.x == doctest::Approx(0.20f));
    CHECK(v.y == doctest::Approx(2 * h - 0.10f));
    CHECK(v.z == doctest::Approx(0.40f));
    st.hips_translation = HipsTranslation::On;
    v = hips(st);
    CHECK(v.x == doctest::Approx(0.10f));
    CHECK(v.y == doctest::Approx(2 * h - 0.05f));
    st.hips_translation = HipsTranslation::Off;
    v = hips(st);
    CHECK(v == glm::vec3(0, 2 * h, 0));
    st.hips_translation = HipsTranslation::Scaled;
    st.lock_horizontal = true;
    st.floor_offset = 0.03f;
    v = hips(st);
    CHECK(v.x == 0.0f);
    CHECK(v.z == 0.0f);
    CHECK(v.y == doctest::Approx(2 * h - 0.10f + 0.03f));
    st.lock_horizontal = false;
    st.lock_vertical = true;
    st.floor_offset = 0;
    v = hips(st);
    CHECK(v.x == doctest::Approx(0.20f));
    CHECK(v.y == doctest::Approx(2 * h));
    // A user factor on top of the height ratio: 2 x 1.5 = 3 times the performer's travel.
    st.lock_vertical = false;
    st.hips_motion_scale = 1.5f;
    v = hips(st);
    CHECK(v.x == doctest::Approx(0.30f));
    CHECK(v.y == doctest::Approx(2 * h - 0.15f));
    CHECK(v.z == doctest::Approx(0.60f));
    CHECK(rt.drives_position(0));
    CHECK_FALSE(rt.drives_position(1));
}

TEST_CASE("retarget: root motion puts horizontal hips motion and facing yaw on Root, hips world unchanged") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TargetSkeleton flat = copy_of_source(s);
    TargetSkeleton t;
    int root = t.add_bone("Root", -1, BoneTransform{});
    for (int i = 0; i < kBoneCount; ++i) {
        t.add_bone(flat.names[size_t(i)], flat.parents[size_t(i)] < 0 ? root : flat.parents[size_t(i)] + 1,
                   flat.rests[size_t(i)]);
    }
    AutoMapResult am = auto_map(s.kind, t);
    Retargeter rt;
    REQUIRE(rt.setup(s, t, am.mapping));
    CHECK(rt.root_bone() == root);
    const float h = s.rest_offsets[0].y;
    SourcePose p = SourcePose::rest(s);
    p.local_position[0] = glm::vec3(0.30f, h + 0.02f, -0.20f);
    // Facing: 30 degrees of yaw plus some pitch, which must not leak into the root.
    p.local_rotation[0] = glm::angleAxis(glm::radians(30.0f), glm::vec3(0, 1, 0)) *
                          glm::angleAxis(glm::radians(20.0f), glm::vec3(1, 0, 0));
    forward_kinematics(s, p);
    TargetPose plain, rm;
    plain.resize(t.size());
    rm.resize(t.size());
    rt.retarget(p, plain);
    RetargetSettings st;
    st.root_motion = true;
    rt.set_settings(st);
    rt.retarget(p, rm);
    const int hips = rt.target_hips();
    CHECK(plain.global[size_t(root)].position == glm::vec3(0));
    CHECK(rm.global[size_t(root)].position.x == doctest::Approx(0.30f));
    CHECK(rm.global[size_t(root)].position.y == 0.0f);
    CHECK(rm.global[size_t(root)].position.z == doctest::Approx(-0.20f));
    CHECK(angle_deg(rm.global[size_t(root)].rotation,
                    glm::angleAxis(glm::radians(30.0f), glm::vec3(0, 1, 0))) < 1e-3f);
    CHECK(rt.drives_position(root));
    // Hips keep the same world transform; their local is now relative to the moving root.
    CHECK(glm::length(rm.global[size_t(hips)].position - plain.global[size_t(hips)].position) < 1e-6f);
    CHECK(angle_deg(rm.global[size_t(hips)].rotation, plain.global[size_t(hips)].rotation) < 1e-3f);
    glm::vec3 local = glm::inverse(rm.global[size_t(root)].rotation) *
                      (glm::vec3(0.30f, h + 0.02f, -0.20f) - rm.global[size_t(root)].position);
    CHECK(glm::length(rm.local[size_t(hips)].position - local) < 1e-6f);
    CHECK(std::fabs(rm.local[size_t(hips)].position.x) < 1e-6f);
}

TEST_CASE("retarget: mirror swaps left and right as a reflection through x = 0") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    for (int b = 0; b < kBoneCount; ++b) {
        glm::vec3 o = s.rest_offsets[size_t(mirror_bone(s.kind, b))];
        REQUIRE(glm::length(s.rest_offsets[size_t(b)] - glm::vec3(-o.x, o.y, o.z)) <
                1e-6f); // symmetric template
    }
    CHECK(mirror_bone(s.kind, bone("LeftHandPinky3")) == bone("RightHandPinky3"));
    CHECK(mirror_bone(s.kind, bone("Neck1")) == bone("Neck1"));
    TargetSkeleton t = copy_of_source(s);
    Retargeter rt;
    REQUIRE(rt.setup(s, t, identity_mapping(t, s.kind)));
    RetargetSettings st;
    st.mirror = true;
    st.hips_translation = HipsTranslation::On;
    rt.set_settings(st);
    std::mt19937 rng(11);
    TargetPose out;
    out.resize(t.size());
    float max_err = 0;
    for (int trial = 0; trial < 20; ++trial) {
        SourcePose p = random_pose(s, rng);
        rt.retarget(p, out);
        for (int b = 0; b < kBoneCount; ++b) {
            glm::vec3 m = p.global_position[size_t(mirror_bone(s.kind, b))];
            max_err =
                std::max(max_err, glm::length(out.global[size_t(b)].position - glm::vec3(-m.x, m.y, m.z)));
        }
    }
    MESSAGE("mirror: max reflected joint position error " << max_err << " m");
    CHECK(max_err < 1e-5f);
    // A raised left arm becomes a raised right arm.
    SourcePose p = SourcePose::rest(s);
    p.local_rotation[size_t(bone("LeftArm"))] = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
    forward_kinematics(s, p);
    rt.retarget(p, out);
    CHECK(out.global[size_t(bone("RightHand"))].position.y > out.global[size_t(bone("Head"))].position.y);
    CHECK(out.global[size_t(bone("LeftHand"))].position.x > 0.5f);
}

TEST_CASE("retarget: enable masks leave disabled fingers at the reference pose") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TargetSkeleton t = copy_of_source(s);
    Retargeter rt;
    REQUIRE(rt.setup(s, t, identity_mapping(t, s.kind)));
    RetargetSettings st;
    st.enabled_groups = kGroupAll & ~uint32_t(kGroupLeftHand) & ~uint32_t(kGroupRightIndex);
    rt.set_settings(st);
    std::mt19937 rng(5);
    SourcePose p = random_pose(s, rng);
    TargetPose out;
    out.resize(t.size());
    rt.retarget(p, out);
    CHECK(bone_group(bone("LeftHandThumb2")) == kGroupLeftThumb);
    CHECK(bone_group(bone("RightInHandIndex")) == kGroupRightIndex);
    CHECK(bone_group(bone("RightHand")) == kGroupBody);
    for (int b = 0; b < kBoneCount; ++b) {
        bool off = (bone_group(b) & st.enabled_groups) == 0;
        float a = angle_deg(out.local[size_t(b)].rotation, p.local_rotation[size_t(b)]);
        if (off) {
            CHECK(angle_deg(out.local[size_t(b)].rotation, glm::quat(1, 0, 0, 0)) < 1e-4f);
        } else {
            CHECK(a < 1e-3f);
        }
    }
}

TEST_CASE("retarget: a rig facing -Z is detected; facing_yaw turns on top; raw skeleton space is wrong") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    std::array<glm::quat, kBoneCount> rests;
    rests.fill(glm::quat(1, 0, 0, 0));
    rests[0] = glm::angleAxis(glm::pi<float>(), glm::vec3(0, 1, 0));
    TargetSkeleton t = copy_of_source(s, &rests);
    // Joint positions turned with the rig.
    for (int i = 1; i < kBoneCount; ++i) {
        t.rests[size_t(i)].position = s.rest_offsets[size_t(i)];
    }
    Retargeter rt;
    REQUIRE(rt.setup(s, t, identity_mapping(t, s.kind)));
    CHECK(rt.rig_frame().description == "up +Y, forward -Z (faces -Z in the model)");
    SourcePose p = SourcePose::rest(s);
    p.local_rotation[size_t(bone("LeftArm"))] = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
    p.local_position[0] += glm::vec3(0, 0, 0.5f); // walks forward
    forward_kinematics(s, p);
    TargetPose out;
    out.resize(t.size());
    const int lh = bone("LeftHand"), la = bone("LeftArm");
    auto check_right = [&] {
        rt.retarget(p, out);
        CHECK(out.global[size_t(la)].position.x < -0.1f); // the rig's left is -X
        CHECK(out.global[size_t(lh)].position.y > out.global[size_t(la)].position.y + 0.5f);
        CHECK(out.global[0].position.z == doctest::Approx(-0.5f)); // forward is -Z for this rig
    };
    check_right();
    // The raw skeleton space (the behaviour before rig frames) lowers the raised arm...
    RetargetSettings st;
    st.rig_frame = RigFrameMode::Skeleton;
    rt.set_settings(st);
    rt.retarget(p, out);
    CHECK(out.global[size_t(lh)].position.y < out.global[size_t(la)].position.y);
    // ... which a facing yaw of 180 degrees corrects by hand.
    st.target_facing_yaw_degrees = 180;
    rt.set_settings(st);
    check_right();
    // On the detected frame the same yaw turns the motion around: walking forward goes to +Z.
    st.rig_frame = RigFrameMode::Auto;
    rt.set_settings(st);
    rt.retarget(p, out);
    CHECK(out.global[0].position.z == doctest::Approx(0.5f));
}

TEST_CASE("retarget: setup rejects a target bone mapped twice; retarget() does not allocate") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    TargetSkeleton t = copy_of_source(s);
    BoneMapping m = identity_mapping(t, s.kind);
    m.target[5] = m.target[4];
    Retargeter rt;
    std::string err;
    CHECK_FALSE(rt.setup(s, t, m, &err));
    CHECK(err.find("twice") != std::string::npos);
    REQUIRE(rt.setup(s, t, identity_mapping(t, s.kind), &err));
    RetargetSettings st;
    st.mirror = true;
    st.root_motion = true;
    rt.set_settings(st);
    std::mt19937 rng(2);
    SourcePose p = random_pose(s, rng);
    TargetPose out;
    out.resize(t.size());
    uint64_t before = allocation_count();
    for (int i = 0; i < 100; ++i) {
        rt.retarget(p, out);
    }
    CHECK(allocation_count() == before);
}

TEST_CASE(
    "retarget: unmapped target bones in the middle of a chain keep their rest; children still move right") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    std::mt19937 rng(17);
    TargetSkeleton flat = copy_of_source(s);
    // Insert an unmapped helper with an odd rest between Spine2 and Neck, and a twist bone between
    // LeftArm and LeftForeArm.
    TargetSkeleton t;
    std::vector<int> remap(kBoneCount, -1);
    int neck_helper = -1, twist = -1;
    std::vector<glm::quat> rest_global;
    auto add = [&](const std::string& name, int parent, BoneTransform r) {
        glm::quat pg = parent < 0 ? glm::quat(1, 0, 0, 0) : rest_global[size_t(parent)];
        rest_global.push_back(pg * r.rotation);
        return t.add_bone(name, parent, r);
    };
    for (int i = 0; i < kBoneCount; ++i) {
        int p = flat.parents[size_t(i)] < 0 ? -1 : remap[size_t(flat.parents[size_t(i)])];
        BoneTransform r = flat.rests[size_t(i)];
        const std::string& name = flat.names[size_t(i)];
        if (name == "Neck" || name == "LeftForeArm") {
            BoneTransform h;
            h.rotation = random_rotation(rng);
            int helper = add(name == "Neck" ? "NeckHelper" : "LeftUpperArmTwist", p, h);
            (name == "Neck" ? neck_helper : twist) = helper;
            r.rotation = glm::inverse(h.rotation) * r.rotation; // same joint positions and rest globals
            r.position = glm::inverse(h.rotation) * r.position;
            p = helper;
        }
        remap[size_t(i)] = add(name, p, r);
    }
    AutoMapResult am = auto_map(s.kind, t);
    CHECK(am.mapping.mapped_count() == kBoneCount);
    Retargeter rt;
    REQUIRE(rt.setup(s, t, am.mapping));
    std::vector<int> order;
    REQUIRE(t.processing_order(order));
    TargetPose out;
    out.resize(t.size());
    float max_rot = 0, max_pos = 0;
    for (int trial = 0; trial < 20; ++trial) {
        SourcePose p = random_pose(s, rng);
        rt.retarget(p, out);
        CHECK(angle_deg(out.local[size_t(neck_helper)].rotation, t.rests[size_t(neck_helper)].rotation) <
              1e-5f);
        CHECK(angle_deg(out.local[size_t(twist)].rotation, t.rests[size_t(twist)].rotation) < 1e-5f);
        TargetPose fk = out;
        forward_kinematics(t, order, fk);
        for (int b = 0; b < kBoneCount; ++b) {
            int tb = remap[size_t(b)];
            glm::quat delta = fk.global[size_t(tb)].rotation * glm::inverse(rest_global[size_t(tb)]);
            max_rot = std::max(max_rot, angle_deg(delta, p.global_rotation[size_t(b)]));
            max_pos =
                std::max(max_pos, glm::length(fk.global[size_t(tb)].position - p.global_position[size_t(b)]));
        }
    }
    MESSAGE("unmapped helpers: max world rotation error " << max_rot << " deg, joint position " << max_pos
                                                          << " m");
    CHECK(max_rot < 0.01f);
    CHECK(max_pos < 1e-4f);
}
