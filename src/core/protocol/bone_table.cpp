#include "bone_table.h"

#include <string>

namespace axis {

namespace {

// One row of a skeleton: a joint's name, its parent's index and its rest offset from the parent.
struct BoneRow {
    std::string_view name;
    int parent;
    glm::vec3 rest_offset;
};

// Axis Studio, joints 0-35 (Hips to the right little finger; the left arm is mirrored from the
// right below). Rest offsets in cm from the Axis Studio PNS template (neuron_mocap_live-blender
// ops/armature/PNS.bvh); Axis Neuron's "PN Pro" template (PN Pro.bvh) is the delta further down.
// Constants here so that the core does not depend on any data file at run time.
constexpr BoneRow kAxisStudio[] = {
    {"Hips", -1, {0.0f, 91.43f, 0.0f}},
    {"RightUpLeg", 0, {-9.25f, 0.0f, 0.0f}},
    {"RightLeg", 1, {0.0f, -41.87f, 0.0f}},
    {"RightFoot", 2, {0.0f, -41.87f, 0.0f}},
    {"LeftUpLeg", 0, {9.25f, 0.0f, 0.0f}},
    {"LeftLeg", 4, {0.0f, -41.87f, 0.0f}},
    {"LeftFoot", 5, {0.0f, -41.87f, 0.0f}},
    {"Spine", 0, {0.0f, 7.818f, 0.0f}},
    {"Spine1", 7, {0.0f, 17.31f, 0.0f}},
    {"Spine2", 8, {0.0f, 12.285f, 0.0f}},
    {"Neck", 9, {0.0f, 18.427f, 0.0f}},
    {"Neck1", 10, {0.0f, 4.735f, 0.0f}},
    {"Head", 11, {0.0f, 4.735f, 0.0f}},
    {"RightShoulder", 9, {-2.792f, 12.843f, 0.0f}},
    {"RightArm", 13, {-13.208f, 0.0f, 0.0f}},
    {"RightForeArm", 14, {-26.5f, 0.0f, 0.0f}},
    {"RightHand", 15, {-26.0f, 0.0f, 0.0f}},
    {"RightHandThumb1", 16, {-2.489f, 0.19f, 3.121f}},
    {"RightHandThumb2", 17, {-3.683f, 0.0f, 0.0f}},
    {"RightHandThumb3", 18, {-2.558f, 0.0f, 0.0f}},
    {"RightInHandIndex", 16, {-3.224f, 0.508f, 1.978f}},
    {"RightHandIndex1", 20, {-5.217f, -0.091f, 0.999f}},
    {"RightHandIndex2", 21, {-3.619f, 0.0f, 0.0f}},
    {"RightHandIndex3", 22, {-2.052f, 0.0f, 0.0f}},
    {"RightInHandMiddle", 16, {-3.382f, 0.517f, 0.757f}},
    {"RightHandMiddle1", 24, {-5.174f, -0.084f, 0.314f}},
    {"RightHandMiddle2", 25, {-3.949f, 0.0f, 0.0f}},
    {"RightHandMiddle3", 26, {-2.476f, 0.0f, 0.0f}},
    {"RightInHandRing", 16, {-3.365f, 0.538f, -0.129f}},
    {"RightHandRing1", 28, {-4.635f, -0.022f, -0.479f}},
    {"RightHandRing2", 29, {-3.442f, 0.0f, 0.0f}},
    {"RightHandRing3", 30, {-2.388f, 0.0f, 0.0f}},
    {"RightInHandPinky", 16, {-3.161f, 0.469f, -1.202f}},
    {"RightHandPinky1", 32, {-4.141f, -0.022f, -1.091f}},
    {"RightHandPinky2", 33, {-2.757f, 0.0f, 0.0f}},
    {"RightHandPinky3", 34, {-1.742f, 0.0f, 0.0f}},
};

// Axis Neuron differs from Axis Studio only in the chain from Spine to the shoulders
// (docs/protocol.md §5.2): index 10 is Spine3 (Axis Studio's Neck) and 11 is Neck (Axis Studio's
// Neck1), both shoulders hang from Spine3, and PN Pro's spine and neck are shorter. These rows
// replace Axis Studio's; every other row (legs, arms, fingers) is the same in both.
struct NeuronRow {
    int bone;
    BoneRow row;
};
constexpr NeuronRow kAxisNeuronDelta[] = {
    {7, {"Spine", 0, {0.0f, 14.782f, 0.0f}}},
    {8, {"Spine1", 7, {0.0f, 10.003f, 0.0f}}},
    {9, {"Spine2", 8, {0.0f, 10.416f, 0.0f}}},
    {10, {"Spine3", 9, {0.0f, 10.003f, 0.0f}}},
    {11, {"Neck", 10, {0.0f, 10.692f, 0.0f}}},
    {12, {"Head", 11, {0.0f, 9.47f, 0.0f}}},
    {13, {"RightShoulder", 10, {-2.792f, 5.108f, 0.0f}}},
    {36, {"LeftShoulder", 10, {2.792f, 5.108f, 0.0f}}},
};

void set_row(BoneTable& table, int bone, const BoneRow& row) {
    table.names[size_t(bone)] = row.name;
    table.parents[size_t(bone)] = row.parent;
    table.rest_offsets[size_t(bone)] = row.rest_offset;
}

// The left arm (36-58, shoulder to little finger) is the mirror image of the right arm (13-35),
// as in both templates: the same joints in the same order, "Left" for "Right", x negated, and
// parents 23 further on except the shoulder's, which both share.
constexpr int kRightArm = 13, kLeftArm = 36, kArmJoints = kLeftArm - kRightArm;
static_assert(sizeof kAxisStudio / sizeof kAxisStudio[0] == size_t(kLeftArm), "rows up to the left arm");
static_assert(kLeftArm + kArmJoints == kBoneCount, "the left arm ends the table");

BoneRow mirrored_left(int right_bone) {
    static const std::array<std::string, kArmJoints> names = [] {
        std::array<std::string, kArmJoints> out;
        for (int k = 0; k < kArmJoints; ++k) {
            out[size_t(k)] = "Left" + std::string(kAxisStudio[kRightArm + k].name.substr(5)); // after "Right"
        }
        return out;
    }();
    const BoneRow& right = kAxisStudio[right_bone];
    const glm::vec3& o = right.rest_offset;
    return {names[size_t(right_bone - kRightArm)],
            right.parent < kRightArm ? right.parent : right.parent + kArmJoints,
            {-o.x, o.y, o.z}};
}

BoneTable make_axis_studio() {
    BoneTable table{SkeletonKind::AxisStudio, {}, {}, {}};
    for (int b = 0; b < kLeftArm; ++b) {
        set_row(table, b, kAxisStudio[b]);
    }
    for (int k = 0; k < kArmJoints; ++k) {
        set_row(table, kLeftArm + k, mirrored_left(kRightArm + k));
    }
    return table;
}

BoneTable make_axis_neuron() {
    BoneTable table = make_axis_studio();
    table.kind = SkeletonKind::AxisNeuron;
    for (const NeuronRow& d : kAxisNeuronDelta) {
        set_row(table, d.bone, d.row);
    }
    return table;
}

// Function-local statics: built on first use, so safe from other translation units' initialisers.
const BoneTable& axis_studio() {
    static const BoneTable table = make_axis_studio();
    return table;
}

const BoneTable& axis_neuron() {
    static const BoneTable table = make_axis_neuron();
    return table;
}

// docs/protocol.md §5.3: Axis Neuron calc order. The head/neck/spine chain runs top-down there.
constexpr int kLegacyCalcToBvh[kBoneCount] = {
    0,  1,  2,  3,  4,  5,  6,  13, 14, 15, 16, 36, 37, 38, 39, 12, 11, 10, 9,  8,
    7,  17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35,
    40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58,
};

} // namespace

const BoneTable& bone_table(SkeletonKind kind) {
    return kind == SkeletonKind::AxisNeuron ? axis_neuron() : axis_studio();
}

int find_bone(SkeletonKind kind, std::string_view name) {
    const BoneTable& table = bone_table(kind);
    for (int i = 0; i < kBoneCount; ++i) {
        if (table.names[size_t(i)] == name) {
            return i;
        }
    }
    return -1;
}

int legacy_calc_to_bvh_index(int calc_index) {
    if (calc_index < 0 || calc_index >= kBoneCount) {
        return -1;
    }
    return kLegacyCalcToBvh[calc_index];
}

} // namespace axis
