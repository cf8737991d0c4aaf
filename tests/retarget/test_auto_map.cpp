// Auto-mapping presets: Axis, SkeletonProfileHumanoid, Mixamo, Unity, VRM 0.x, Blender / UE names.
#include "core/retarget/auto_map.h"
#include "core/retarget/retargeter.h"

#include <doctest/doctest.h>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

using namespace axis;

namespace {

// A rig from (name, parent name) pairs, parents listed first. Rests do not matter for naming.
TargetSkeleton rig(const std::vector<std::pair<std::string, std::string>>& bones) {
    TargetSkeleton t;
    for (const auto& [name, parent] : bones) {
        t.add_bone(name, parent.empty() ? -1 : t.find(parent), BoneTransform{});
    }
    return t;
}

// Adds a side's arm, hand, fingers and leg, with a per-convention name function.
using Namer = std::string (*)(const std::string& side, const std::string& part);

void check_unique(const AutoMapResult& r) {
    std::set<int> seen;
    for (int t : r.mapping.target) {
        if (t >= 0) {
            CHECK(seen.insert(t).second);
        }
    }
}

// Expected: Axis name -> target name ("" for unmapped).
void check_map(SkeletonKind kind, const TargetSkeleton& t, const AutoMapResult& r,
               const std::map<std::string, std::string>& expected) {
    check_unique(r);
    for (const auto& [axis_name, target_name] : expected) {
        int s = find_bone(kind, axis_name);
        REQUIRE(s >= 0);
        int got = r.mapping.target[size_t(s)];
        INFO(axis_name << " -> " << (got >= 0 ? t.names[size_t(got)] : std::string("(none)")));
        if (target_name.empty()) {
            CHECK(got == -1);
        } else {
            CHECK(got == t.find(target_name));
            CHECK(r.score[size_t(s)] >= 0.8f);
        }
    }
    CHECK(int(r.unmapped_source.size()) == kBoneCount - r.mapping.mapped_count());
    CHECK(int(r.unmapped_target.size()) == t.size() - r.mapping.mapped_count());
}

std::vector<std::pair<std::string, std::string>>
humanoid(const std::string& prefix, const std::vector<std::string>& spine,
         std::string (*name)(const std::string&, const std::string&)) {
    std::vector<std::pair<std::string, std::string>> b;
    std::string hips = prefix + name("", "Hips");
    b.push_back({hips, ""});
    std::string prev = hips;
    for (const std::string& s : spine) {
        b.push_back({prefix + s, prev});
        prev = prefix + s;
    }
    std::string chest = prev;
    b.push_back({prefix + name("", "Neck"), chest});
    b.push_back({prefix + name("", "Head"), prefix + name("", "Neck")});
    for (std::string side : {"L", "R"}) {
        auto n = [&](const char* part) { return prefix + name(side, part); };
        b.push_back({n("Shoulder"), chest});
        b.push_back({n("UpperArm"), n("Shoulder")});
        b.push_back({n("LowerArm"), n("UpperArm")});
        b.push_back({n("Hand"), n("LowerArm")});
        for (const char* f : {"Thumb", "Index", "Middle", "Ring", "Little"}) {
            std::string p = n("Hand");
            for (int k = 0; k < 4; ++k) {
                std::string part = std::string(f) + "#" + std::to_string(k);
                std::string nm = name(side, part);
                if (nm.empty()) {
                    continue;
                }
                b.push_back({prefix + nm, p});
                p = prefix + nm;
            }
        }
        b.push_back({n("UpperLeg"), hips});
        b.push_back({n("LowerLeg"), n("UpperLeg")});
        b.push_back({n("Foot"), n("LowerLeg")});
        b.push_back({n("Toes"), n("Foot")});
    }
    return b;
}

} // namespace

TEST_CASE("auto-map: Axis names map exactly, score 1") {
    for (SkeletonKind kind : {SkeletonKind::AxisStudio, SkeletonKind::AxisNeuron}) {
        const BoneTable& table = bone_table(kind);
        TargetSkeleton t;
        for (int i = 0; i < kBoneCount; ++i) {
            t.add_bone(std::string(table.names[size_t(i)]), table.parents[size_t(i)], BoneTransform{});
        }
        AutoMapResult r = auto_map(kind, t);
        CHECK(r.mapping.mapped_count() == kBoneCount);
        CHECK(r.unmapped_source.empty());
        CHECK(r.unmapped_target.empty());
        for (int i = 0; i < kBoneCount; ++i) {
            CHECK(r.mapping.target[size_t(i)] == i);
            CHECK(r.score[size_t(i)] == 1.0f);
        }
    }
}

TEST_CASE("auto-map: SkeletonProfileHumanoid names") {
    static auto name = [](const std::string& side, const std::string& part) -> std::string {
        std::string s = side == "L" ? "Left" : side == "R" ? "Right" : "";
        size_t hash = part.find('#');
        if (hash == std::string::npos) {
            return s + part;
        }
        std::string f = part.substr(0, hash);
        int k = part[hash + 1] - '0';
        if (f == "Thumb") {
            static const char* seg[] = {"Metacarpal", "Proximal", "Distal", nullptr};
            return seg[k] ? s + f + seg[k] : "";
        }
        static const char* seg[] = {"Proximal", "Intermediate", "Distal", nullptr};
        return seg[k] ? s + f + seg[k] : "";
    };
    auto bones = humanoid("", {"Spine", "Chest", "UpperChest"}, name);
    bones.insert(bones.begin(), {"Root", ""});
    bones[1].second = "Root";
    bones.push_back({"LeftEye", "Head"});
    bones.push_back({"RightEye", "Head"});
    bones.push_back({"Jaw", "Head"});
    TargetSkeleton t = rig(bones);
    CHECK(t.size() == 56);
    AutoMapResult r = auto_map(SkeletonKind::AxisStudio, t);
    check_map(SkeletonKind::AxisStudio, t, r,
              {{"Hips", "Hips"},
               {"Spine", "Spine"},
               {"Spine1", "Chest"},
               {"Spine2", "UpperChest"},
               {"Neck", "Neck"},
               {"Neck1", ""},
               {"Head", "Head"},
               {"LeftShoulder", "LeftShoulder"},
               {"LeftArm", "LeftUpperArm"},
               {"LeftForeArm", "LeftLowerArm"},
               {"LeftHand", "LeftHand"},
               {"LeftHandThumb1", "LeftThumbMetacarpal"},
               {"LeftHandThumb2", "LeftThumbProximal"},
               {"LeftHandThumb3", "LeftThumbDistal"},
               {"LeftInHandIndex", ""},
               {"LeftHandIndex1", "LeftIndexProximal"},
               {"LeftHandIndex2", "LeftIndexIntermediate"},
               {"LeftHandIndex3", "LeftIndexDistal"},
               {"RightHandPinky1", "RightLittleProximal"},
               {"RightHandPinky3", "RightLittleDistal"},
               {"RightUpLeg", "RightUpperLeg"},
               {"RightLeg", "RightLowerLeg"},
               {"RightFoot", "RightFoot"}});
    CHECK(r.mapping.mapped_count() == 59 - 9); // no Neck1, no 8 InHand bones
    std::set<std::string> unmapped;
    for (int b : r.unmapped_target) {
        unmapped.insert(t.names[size_t(b)]);
    }
    CHECK(unmapped == std::set<std::string>{"Root", "LeftEye", "RightEye", "Jaw", "LeftToes", "RightToes"});
}

TEST_CASE("auto-map: Mixamo (mixamorig:LeftArm), end bones left alone") {
    static auto name = [](const std::string& side, const std::string& part) -> std::string {
        std::string s = side == "L" ? "Left" : side == "R" ? "Right" : "";
        static const std::map<std::string, std::string> m = {{"UpperArm", "Arm"},
                                                             {"LowerArm", "ForeArm"},
                                                             {"UpperLeg", "UpLeg"},
                                                             {"LowerLeg", "Leg"},
                                                             {"Toes", "ToeBase"}};
        size_t hash = part.find('#');
        if (hash == std::string::npos) {
            auto it = m.find(part);
            return s + (it == m.end() ? part : it->second);
        }
        std::string f = part.substr(0, hash);
        if (f == "Little") {
            f = "Pinky";
        }
        return s + "Hand" + f + std::to_string(part[hash + 1] - '0' + 1);
    };
    auto bones = humanoid("mixamorig:", {"Spine", "Spine1", "Spine2"}, name);
    bones.push_back({"mixamorig:HeadTop_End", "mixamorig:Head"});
    TargetSkeleton t = rig(bones);
    AutoMapResult r = auto_map(SkeletonKind::AxisStudio, t);
    check_map(SkeletonKind::AxisStudio, t, r,
              {{"Hips", "mixamorig:Hips"},
               {"Spine1", "mixamorig:Spine1"},
               {"Spine2", "mixamorig:Spine2"},
               {"Head", "mixamorig:Head"},
               {"LeftArm", "mixamorig:LeftArm"},
               {"LeftForeArm", "mixamorig:LeftForeArm"},
               {"RightUpLeg", "mixamorig:RightUpLeg"},
               {"RightLeg", "mixamorig:RightLeg"},
               {"LeftHandThumb1", "mixamorig:LeftHandThumb1"},
               {"LeftHandThumb3", "mixamorig:LeftHandThumb3"},
               {"LeftInHandMiddle", ""},
               {"LeftHandMiddle1", "mixamorig:LeftHandMiddle1"},
               {"RightHandPinky2", "mixamorig:RightHandPinky2"}});
    for (int b : r.unmapped_target) {
        std::string n = t.names[size_t(b)];
        INFO(n);
        CHECK((n.back() == '4' || n.find("End") != std::string::npos ||
               n.find("ToeBase") != std::string::npos));
    }
}

TEST_CASE("auto-map: Unity humanoid and VRM 0.x names") {
    static auto unity = [](const std::string& side, const std::string& part) -> std::string {
        std::string s = side == "L" ? "Left" : side == "R" ? "Right" : "";
        size_t hash = part.find('#');
        if (hash == std::string::npos) {
            return s + part;
        }
        static const char* seg[] = {"Proximal", "Intermediate", "Distal", nullptr};
        const char* g = seg[part[hash + 1] - '0'];
        return g ? s + " " + part.substr(0, hash) + " " + g : ""; // "Left Thumb Proximal"
    };
    TargetSkeleton u = rig(humanoid("", {"Spine", "Chest", "UpperChest"}, unity));
    AutoMapResult ru = auto_map(SkeletonKind::AxisStudio, u);
    check_map(SkeletonKind::AxisStudio, u, ru,
              {{"Spine1", "Chest"},
               {"LeftArm", "LeftUpperArm"},
               {"LeftHandThumb1", "Left Thumb Proximal"},
               {"LeftHandThumb2", "Left Thumb Intermediate"},
               {"LeftHandThumb3", "Left Thumb Distal"},
               {"RightHandIndex1", "Right Index Proximal"},
               {"RightInHandIndex", ""},
               {"LeftLeg", "LeftLowerLeg"}});

    static auto vrm = [](const std::string& side, const std::string& part) -> std::string {
        std::string s = side.empty() ? "C" : side;
        size_t hash = part.find('#');
        if (hash == std::string::npos) {
            return "J_Bip_" + s + "_" + (part == "Toes" ? std::string("ToeBase") : part);
        }
        int k = part[hash + 1] - '0';
        return k < 3 ? "J_Bip_" + s + "_" + part.substr(0, hash) + std::to_string(k + 1) : "";
    };
    auto bones = humanoid("", {"J_Bip_C_Spine", "J_Bip_C_Chest", "J_Bip_C_UpperChest"}, vrm);
    TargetSkeleton v = rig(bones);
    AutoMapResult rv = auto_map(SkeletonKind::AxisStudio, v);
    check_map(SkeletonKind::AxisStudio, v, rv,
              {{"Hips", "J_Bip_C_Hips"},
               {"Spine", "J_Bip_C_Spine"},
               {"Spine2", "J_Bip_C_UpperChest"},
               {"Neck", "J_Bip_C_Neck"},
               {"LeftShoulder", "J_Bip_L_Shoulder"},
               {"LeftArm", "J_Bip_L_UpperArm"},
               {"RightForeArm", "J_Bip_R_LowerArm"},
               {"LeftHandThumb1", "J_Bip_L_Thumb1"},
               {"LeftHandPinky3", "J_Bip_L_Little3"},
               {"RightUpLeg", "J_Bip_R_UpperLeg"},
               {"RightFoot", "J_Bip_R_Foot"}});
}

TEST_CASE("auto-map: Blender conventions (upper_arm.L, Spine.001) and UE-style (thigh_r, spine_01)") {
    TargetSkeleton b = rig({{"Hips", ""},
                            {"Spine", "Hips"},
                            {"Spine.001", "Spine"},
                            {"Spine.002", "Spine.001"},
                            {"Neck", "Spine.002"},
                            {"Head", "Neck"},
                            {"shoulder.L", "Spine.002"},
                            {"upper_arm.L", "shoulder.L"},
                            {"forearm.L", "upper_arm.L"},
                            {"hand.L", "forearm.L"},
                            {"thumb.01.L", "hand.L"},
                            {"thumb.02.L", "thumb.01.L"},
                            {"thumb.03.L", "thumb.02.L"},
                            {"f_index.01.L", "hand.L"},
                            {"f_index.02.L", "f_index.01.L"},
                            {"f_index.03.L", "f_index.02.L"},
                            {"thigh.L", "Hips"},
                            {"shin.L", "thigh.L"},
                            {"foot.L", "shin.L"},
                            {"toe.L", "foot.L"}});
    AutoMapResult rb = auto_map(SkeletonKind::AxisStudio, b);
    check_map(SkeletonKind::AxisStudio, b, rb,
              {{"Spine", "Spine"},
               {"Spine1", "Spine.001"},
               {"Spine2", "Spine.002"},
               {"LeftShoulder", "shoulder.L"},
               {"LeftArm", "upper_arm.L"},
               {"LeftForeArm", "forearm.L"},
               {"LeftHand", "hand.L"},
               {"LeftHandThumb1", "thumb.01.L"},
               {"LeftHandIndex1", "f_index.01.L"},
               {"LeftHandIndex3", "f_index.03.L"},
               {"LeftUpLeg", "thigh.L"},
               {"LeftLeg", "shin.L"},
               {"LeftFoot", "foot.L"},
               {"RightArm", ""}});

    TargetSkeleton ue = rig({{"root", ""},
                             {"pelvis", "root"},
                             {"spine_01", "pelvis"},
                             {"spine_02", "spine_01"},
                             {"spine_03", "spine_02"},
                             {"neck_01", "spine_03"},
                             {"head", "neck_01"},
                             {"clavicle_r", "spine_03"},
                             {"upperarm_r", "clavicle_r"},
                             {"upperarm_twist_01_r", "upperarm_r"},
                             {"lowerarm_r", "upperarm_r"},
                             {"hand_r", "lowerarm_r"},
                             {"index_01_r", "hand_r"},
                             {"index_02_r", "index_01_r"},
                             {"index_03_r", "index_02_r"},
                             {"thigh_r", "pelvis"},
                             {"calf_r", "thigh_r"},
                             {"foot_r", "calf_r"},
                             {"ball_r", "foot_r"}});
    AutoMapResult ru = auto_map(SkeletonKind::AxisStudio, ue);
    check_map(SkeletonKind::AxisStudio, ue, ru,
              {{"Hips", "pelvis"},
               {"Spine", "spine_01"},
               {"Spine1", "spine_02"},
               {"Spine2", "spine_03"},
               {"Neck", "neck_01"},
               {"Head", "head"},
               {"RightShoulder", "clavicle_r"},
               {"RightArm", "upperarm_r"},
               {"RightForeArm", "lowerarm_r"},
               {"RightHand", "hand_r"},
               {"RightInHandIndex", ""},
               {"RightHandIndex1", "index_01_r"},
               {"RightUpLeg", "thigh_r"},
               {"RightLeg", "calf_r"},
               {"RightFoot", "foot_r"}});
    // The root bone is found for root motion.
    Retargeter rt;
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    REQUIRE(rt.setup(s, ue, ru.mapping));
    CHECK(rt.root_bone() == ue.find("root"));
}

TEST_CASE(
    "auto-map: Axis Neuron legacy skeleton maps four spine bones, and duplicates never share a target") {
    TargetSkeleton t = rig({{"Hips", ""},
                            {"Spine", "Hips"},
                            {"Chest", "Spine"},
                            {"Neck", "Chest"},
                            {"Head", "Neck"},
                            {"LeftUpperArm", "Chest"},
                            {"LeftArm", "Chest"}}); // two candidates for one slot
    AutoMapResult r = auto_map(SkeletonKind::AxisNeuron, t);
    check_unique(r);
    CHECK(r.mapping.target[size_t(find_bone(SkeletonKind::AxisNeuron, "Spine1"))] == t.find("Chest"));
    CHECK(r.mapping.target[size_t(find_bone(SkeletonKind::AxisNeuron, "Spine3"))] == -1);
    CHECK(r.mapping.target[size_t(find_bone(SkeletonKind::AxisNeuron, "LeftArm"))] == t.find("LeftArm"));
    CHECK(r.score[size_t(find_bone(SkeletonKind::AxisNeuron, "LeftArm"))] == 1.0f);
    bool upper_unmapped = false;
    for (int b : r.unmapped_target) {
        upper_unmapped |= t.names[size_t(b)] == "LeftUpperArm";
    }
    CHECK(upper_unmapped);
}

namespace {

// A rig from (name, parent name, position in skeleton space) rows: rests are translations only.
TargetSkeleton placed_rig(const std::vector<std::tuple<std::string, std::string, glm::vec3>>& bones) {
    TargetSkeleton t;
    std::vector<glm::vec3> at;
    for (const auto& [name, parent, position] : bones) {
        const int p = parent.empty() ? -1 : t.find(parent);
        BoneTransform r;
        r.position = position - (p < 0 ? glm::vec3(0) : at[size_t(p)]);
        t.add_bone(name, p, r);
        at.push_back(position);
    }
    return t;
}

std::string mapped_name(const TargetSkeleton& t, const AutoMapResult& r, const char* axis_name) {
    const int b = r.mapping.target[size_t(find_bone(SkeletonKind::AxisStudio, axis_name))];
    return b >= 0 ? t.names[size_t(b)] : std::string();
}

const AutoMapDecision& decision(const AutoMapResult& r, const char* axis_name) {
    return r.decisions[size_t(find_bone(SkeletonKind::AxisStudio, axis_name))];
}

} // namespace

TEST_CASE("auto-map by structure: the spine between hips and neck, fingers counted from the hand, sides "
          "from the body") {
    using V = glm::vec3;
    std::vector<std::tuple<std::string, std::string, V>> b = {{"Hips", "", V(0, 1, 0)},
                                                              {"Abdomen", "Hips", V(0, 1.1f, 0)},
                                                              {"Torso", "Abdomen", V(0, 1.2f, 0)},
                                                              {"Chest", "Torso", V(0, 1.3f, 0)},
                                                              {"Neck", "Chest", V(0, 1.5f, 0)},
                                                              {"Head", "Neck", V(0, 1.6f, 0)},
                                                              {"Head_end", "Head", V(0, 1.8f, 0)}};
    // Sides by the body only: no .L / .R, the left limbs at +X (the character faces +Z).
    for (const auto& [suffix, x] :
         {std::pair{std::string(""), 1.0f}, std::pair{std::string(".001"), -1.0f}}) {
        b.push_back({"Shoulder" + suffix, "Chest", V(0.05f * x, 1.45f, 0)});
        b.push_back({"UpperArm" + suffix, "Shoulder" + suffix, V(0.15f * x, 1.45f, 0)});
        b.push_back({"LowerArm" + suffix, "UpperArm" + suffix, V(0.4f * x, 1.45f, 0)});
        b.push_back({"Hand" + suffix, "LowerArm" + suffix, V(0.65f * x, 1.45f, 0)});
        b.push_back({"Thigh" + suffix, "Hips", V(0.1f * x, 0.95f, 0)});
        b.push_back({"Shin" + suffix, "Thigh" + suffix, V(0.1f * x, 0.5f, 0)});
        b.push_back({"Foot" + suffix, "Shin" + suffix, V(0.1f * x, 0.1f, 0)});
    }
    // Left fingers, each numbered its own way: thumb 1-3 + Nub, index 2-4 + _end, middle 0-2,
    // ring with metacarpal and 1-3, pinky 1-4 (Mixamo: the childless 4th is the tip).
    auto finger = [&](const std::string& hand, const std::vector<std::string>& names, float x, float z) {
        std::string parent = hand;
        for (size_t k = 0; k < names.size(); ++k) {
            b.push_back({names[k], parent, V(x * (0.7f + 0.03f * float(k)), 1.45f, z)});
            parent = names[k];
        }
    };
    finger("Hand", {"Thumb1.L", "Thumb2.L", "Thumb3.L", "Thumb3.L_Nub"}, 1, 0.03f);
    finger("Hand", {"Index2", "Index3", "Index4", "Index4_end"}, 1, 0.02f);
    finger("Hand", {"middle_0", "middle_1", "middle_2"}, 1, 0);
    finger("Hand", {"RingMetacarpal", "Ring1", "Ring2", "Ring3"}, 1, -0.01f);
    finger("Hand", {"Pinky1", "Pinky2", "Pinky3", "Pinky4"}, 1, -0.02f);
    finger("Hand.001", {"Index2.R", "Index3.R", "Index4.R", "Index4.R_end"}, -1, 0.02f);
    const TargetSkeleton t = placed_rig(b);
    const AutoMapResult r = auto_map(SkeletonKind::AxisStudio, t);
    check_unique(r);

    CHECK(mapped_name(t, r, "Spine") == "Abdomen");
    CHECK(mapped_name(t, r, "Spine1") == "Torso");
    CHECK(mapped_name(t, r, "Spine2") == "Chest");
    CHECK(decision(r, "Spine").how == AutoMapHow::Structure);
    CHECK(decision(r, "Spine").why == "1st of 3 bones between the hips and the neck");
    CHECK(decision(r, "Spine2").how == AutoMapHow::Name); // "Chest" says spine, in its place
    CHECK(decision(r, "Neck1").how == AutoMapHow::LeftOut);
    CHECK(decision(r, "Neck1").why.find("neck has 1 bones") != std::string::npos);

    CHECK(mapped_name(t, r, "LeftArm") == "UpperArm");
    CHECK(mapped_name(t, r, "RightArm") == "UpperArm.001");
    CHECK(mapped_name(t, r, "RightUpLeg") == "Thigh.001");
    CHECK(mapped_name(t, r, "LeftFoot") == "Foot");
    CHECK(decision(r, "RightArm").how == AutoMapHow::Structure);
    CHECK(decision(r, "RightArm").why.find("side by structure") != std::string::npos);
    CHECK(decision(r, "RightShoulder").why.find("on the body's right") != std::string::npos);

    CHECK(mapped_name(t, r, "LeftHandThumb3") == "Thumb3.L");
    CHECK(mapped_name(t, r, "LeftHandIndex1") == "Index2");
    CHECK(mapped_name(t, r, "LeftHandIndex3") == "Index4");
    CHECK(decision(r, "LeftHandIndex1").how == AutoMapHow::Structure);
    CHECK(mapped_name(t, r, "LeftHandMiddle1") == "middle_0");
    CHECK(mapped_name(t, r, "LeftHandMiddle3") == "middle_2");
    CHECK(mapped_name(t, r, "LeftInHandMiddle").empty());
    CHECK(mapped_name(t, r, "LeftInHandRing") == "RingMetacarpal");
    CHECK(mapped_name(t, r, "LeftHandRing3") == "Ring3");
    CHECK(mapped_name(t, r, "LeftHandPinky3") == "Pinky3");
    CHECK(mapped_name(t, r, "RightHandIndex3") == "Index4.R");
    std::set<std::string> tips;
    for (const auto& [bone, why] : r.target_notes) {
        if (why.find("tip") != std::string::npos) {
            tips.insert(t.names[size_t(bone)]);
        }
    }
    CHECK(tips == std::set<std::string>{"Thumb3.L_Nub", "Index4_end", "Pinky4", "Index4.R_end"});
    for (const AutoMapDecision& d : r.decisions) {
        CHECK(!d.why.empty());
    }
}

TEST_CASE("auto-map: a humanoid table (VRM roles or profile names) comes before any guess") {
    TargetSkeleton t = rig({{"Hips", ""},
                            {"tummy", "Hips"},
                            {"Spine", "tummy"}, // an Axis name the table calls the chest
                            {"nape", "Spine"},
                            {"skull", "nape"},
                            {"ua.l", "Spine"},
                            {"f2a.l", "ua.l"}});
    HumanoidTable table;
    table.origin = "VRM 0.x humanBones";
    table.bones = {{"hips", "Hips"},  {"spine", "tummy"},       {"chest", "Spine"},      {"neck", "nape"},
                   {"head", "skull"}, {"leftUpperArm", "ua.l"}, {"leftHand", "missing"}, {"jaw", "skull"}};
    const AutoMapResult r = auto_map(SkeletonKind::AxisStudio, t, &table);
    CHECK(r.table_origin == "VRM 0.x humanBones");
    CHECK(mapped_name(t, r, "Spine") == "tummy");
    CHECK(mapped_name(t, r, "Spine1") == "Spine");
    CHECK(mapped_name(t, r, "Neck") == "nape");
    CHECK(mapped_name(t, r, "LeftArm") == "ua.l");
    CHECK(decision(r, "LeftArm").how == AutoMapHow::Table);
    CHECK(decision(r, "LeftArm").why == "from the VRM 0.x humanBones");
    CHECK(r.from_table == 6);
}

TEST_CASE("auto-map: a table read before the import renamed the bones to their roles still maps them") {
    // Godot's BoneMap retarget renames the bones to the profile's names after the importer kept the
    // dock's table (profile name -> the file's bone name): the bones now carry the roles' names.
    TargetSkeleton t = rig({{"Hips", ""},
                            {"Spine", "Hips"},
                            {"Chest", "Spine"},
                            {"Neck", "Chest"},
                            {"Head", "Neck"},
                            {"LeftUpperArm", "Chest"},
                            {"LeftLowerArm", "LeftUpperArm"},
                            {"tail", "Hips"}});
    HumanoidTable table;
    table.origin = "BoneMap (import dock)";
    table.bones = {{"Hips", "mixamorig_Hips"},
                   {"Spine", "mixamorig_Spine"},
                   {"Chest", "mixamorig_Spine1"},
                   {"Neck", "mixamorig_Neck"},
                   {"Head", "mixamorig_Head"},
                   {"LeftUpperArm", "mixamorig_LeftArm"},
                   {"LeftLowerArm", "mixamorig_LeftForeArm"}};
    const AutoMapResult r = auto_map(SkeletonKind::AxisStudio, t, &table);
    CHECK(mapped_name(t, r, "Hips") == "Hips");
    CHECK(mapped_name(t, r, "LeftArm") == "LeftUpperArm");
    CHECK(mapped_name(t, r, "LeftForeArm") == "LeftLowerArm");
    CHECK(mapped_name(t, r, "Neck") == "Neck");
    CHECK(decision(r, "LeftForeArm").how == AutoMapHow::Table);
    CHECK(r.from_table == 7);
}
