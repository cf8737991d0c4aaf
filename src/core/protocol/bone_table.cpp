#include "bone_table.h"

namespace axis {

namespace {

// Rest offsets: the Axis Studio PNS template and the Axis Neuron "PN Pro" template
// (neuron_mocap_live-blender ops/armature/PNS.bvh and PN Pro.bvh), in cm. They are constants here
// so that the core does not depend on any data file at run time.
// Function-local statics: safe to use from other translation units' static initialisers.
const BoneTable& axis_studio() {
    static const BoneTable table{
        SkeletonKind::AxisStudio,
        {{"Hips",
          "RightUpLeg",
          "RightLeg",
          "RightFoot",
          "LeftUpLeg",
          "LeftLeg",
          "LeftFoot",
          "Spine",
          "Spine1",
          "Spine2",
          "Neck",
          "Neck1",
          "Head",
          "RightShoulder",
          "RightArm",
          "RightForeArm",
          "RightHand",
          "RightHandThumb1",
          "RightHandThumb2",
          "RightHandThumb3",
          "RightInHandIndex",
          "RightHandIndex1",
          "RightHandIndex2",
          "RightHandIndex3",
          "RightInHandMiddle",
          "RightHandMiddle1",
          "RightHandMiddle2",
          "RightHandMiddle3",
          "RightInHandRing",
          "RightHandRing1",
          "RightHandRing2",
          "RightHandRing3",
          "RightInHandPinky",
          "RightHandPinky1",
          "RightHandPinky2",
          "RightHandPinky3",
          "LeftShoulder",
          "LeftArm",
          "LeftForeArm",
          "LeftHand",
          "LeftHandThumb1",
          "LeftHandThumb2",
          "LeftHandThumb3",
          "LeftInHandIndex",
          "LeftHandIndex1",
          "LeftHandIndex2",
          "LeftHandIndex3",
          "LeftInHandMiddle",
          "LeftHandMiddle1",
          "LeftHandMiddle2",
          "LeftHandMiddle3",
          "LeftInHandRing",
          "LeftHandRing1",
          "LeftHandRing2",
          "LeftHandRing3",
          "LeftInHandPinky",
          "LeftHandPinky1",
          "LeftHandPinky2",
          "LeftHandPinky3"}},
        {{-1, 0,  1,  2,  0,  4,  5,  0,  7,  8,  9,  10, 11, 9,  13, 14, 15, 16, 17, 18,
          16, 20, 21, 22, 16, 24, 25, 26, 16, 28, 29, 30, 16, 32, 33, 34, 9,  36, 37, 38,
          39, 40, 41, 39, 43, 44, 45, 39, 47, 48, 49, 39, 51, 52, 53, 39, 55, 56, 57}},
        {{{0.0f, 91.43f, 0.0f},        {-9.25f, 0.0f, 0.0f},       {0.0f, -41.87f, 0.0f},
          {0.0f, -41.87f, 0.0f},       {9.25f, 0.0f, 0.0f},        {0.0f, -41.87f, 0.0f},
          {0.0f, -41.87f, 0.0f},       {0.0f, 7.818f, 0.0f},       {0.0f, 17.31f, 0.0f},
          {0.0f, 12.285f, 0.0f},       {0.0f, 18.427f, 0.0f},      {0.0f, 4.735f, 0.0f},
          {0.0f, 4.735f, 0.0f},        {-2.792f, 12.843f, 0.0f},   {-13.208f, 0.0f, 0.0f},
          {-26.5f, 0.0f, 0.0f},        {-26.0f, 0.0f, 0.0f},       {-2.489f, 0.19f, 3.121f},
          {-3.683f, 0.0f, 0.0f},       {-2.558f, 0.0f, 0.0f},      {-3.224f, 0.508f, 1.978f},
          {-5.217f, -0.091f, 0.999f},  {-3.619f, 0.0f, 0.0f},      {-2.052f, 0.0f, 0.0f},
          {-3.382f, 0.517f, 0.757f},   {-5.174f, -0.084f, 0.314f}, {-3.949f, 0.0f, 0.0f},
          {-2.476f, 0.0f, 0.0f},       {-3.365f, 0.538f, -0.129f}, {-4.635f, -0.022f, -0.479f},
          {-3.442f, 0.0f, 0.0f},       {-2.388f, 0.0f, 0.0f},      {-3.161f, 0.469f, -1.202f},
          {-4.141f, -0.022f, -1.091f}, {-2.757f, 0.0f, 0.0f},      {-1.742f, 0.0f, 0.0f},
          {2.792f, 12.843f, 0.0f},     {13.208f, 0.0f, 0.0f},      {26.5f, 0.0f, 0.0f},
          {26.0f, 0.0f, 0.0f},         {2.489f, 0.19f, 3.121f},    {3.683f, 0.0f, 0.0f},
          {2.558f, 0.0f, 0.0f},        {3.224f, 0.508f, 1.978f},   {5.217f, -0.091f, 0.999f},
          {3.619f, 0.0f, 0.0f},        {2.052f, 0.0f, 0.0f},       {3.382f, 0.517f, 0.757f},
          {5.174f, -0.084f, 0.314f},   {3.949f, 0.0f, 0.0f},       {2.476f, 0.0f, 0.0f},
          {3.365f, 0.538f, -0.129f},   {4.635f, -0.022f, -0.479f}, {3.442f, 0.0f, 0.0f},
          {2.388f, 0.0f, 0.0f},        {3.161f, 0.469f, -1.202f},  {4.141f, -0.022f, -1.091f},
          {2.757f, 0.0f, 0.0f},        {1.742f, 0.0f, 0.0f}}},
    };
    return table;
}

const BoneTable& axis_neuron() {
    static const BoneTable table{
        SkeletonKind::AxisNeuron,
        {{"Hips",
          "RightUpLeg",
          "RightLeg",
          "RightFoot",
          "LeftUpLeg",
          "LeftLeg",
          "LeftFoot",
          "Spine",
          "Spine1",
          "Spine2",
          "Spine3",
          "Neck",
          "Head",
          "RightShoulder",
          "RightArm",
          "RightForeArm",
          "RightHand",
          "RightHandThumb1",
          "RightHandThumb2",
          "RightHandThumb3",
          "RightInHandIndex",
          "RightHandIndex1",
          "RightHandIndex2",
          "RightHandIndex3",
          "RightInHandMiddle",
          "RightHandMiddle1",
          "RightHandMiddle2",
          "RightHandMiddle3",
          "RightInHandRing",
          "RightHandRing1",
          "RightHandRing2",
          "RightHandRing3",
          "RightInHandPinky",
          "RightHandPinky1",
          "RightHandPinky2",
          "RightHandPinky3",
          "LeftShoulder",
          "LeftArm",
          "LeftForeArm",
          "LeftHand",
          "LeftHandThumb1",
          "LeftHandThumb2",
          "LeftHandThumb3",
          "LeftInHandIndex",
          "LeftHandIndex1",
          "LeftHandIndex2",
          "LeftHandIndex3",
          "LeftInHandMiddle",
          "LeftHandMiddle1",
          "LeftHandMiddle2",
          "LeftHandMiddle3",
          "LeftInHandRing",
          "LeftHandRing1",
          "LeftHandRing2",
          "LeftHandRing3",
          "LeftInHandPinky",
          "LeftHandPinky1",
          "LeftHandPinky2",
          "LeftHandPinky3"}},
        {{-1, 0,  1,  2,  0,  4,  5,  0,  7,  8,  9,  10, 11, 10, 13, 14, 15, 16, 17, 18,
          16, 20, 21, 22, 16, 24, 25, 26, 16, 28, 29, 30, 16, 32, 33, 34, 10, 36, 37, 38,
          39, 40, 41, 39, 43, 44, 45, 39, 47, 48, 49, 39, 51, 52, 53, 39, 55, 56, 57}},
        {{{0.0f, 91.43f, 0.0f},        {-9.25f, 0.0f, 0.0f},       {0.0f, -41.87f, 0.0f},
          {0.0f, -41.87f, 0.0f},       {9.25f, 0.0f, 0.0f},        {0.0f, -41.87f, 0.0f},
          {0.0f, -41.87f, 0.0f},       {0.0f, 14.782f, 0.0f},      {0.0f, 10.003f, 0.0f},
          {0.0f, 10.416f, 0.0f},       {0.0f, 10.003f, 0.0f},      {0.0f, 10.692f, 0.0f},
          {0.0f, 9.47f, 0.0f},         {-2.792f, 5.108f, 0.0f},    {-13.208f, 0.0f, 0.0f},
          {-26.5f, 0.0f, 0.0f},        {-26.0f, 0.0f, 0.0f},       {-2.489f, 0.19f, 3.121f},
          {-3.683f, 0.0f, 0.0f},       {-2.558f, 0.0f, 0.0f},      {-3.224f, 0.508f, 1.978f},
          {-5.217f, -0.091f, 0.999f},  {-3.619f, 0.0f, 0.0f},      {-2.052f, 0.0f, 0.0f},
          {-3.382f, 0.517f, 0.757f},   {-5.174f, -0.084f, 0.314f}, {-3.949f, 0.0f, 0.0f},
          {-2.476f, 0.0f, 0.0f},       {-3.365f, 0.538f, -0.129f}, {-4.635f, -0.022f, -0.479f},
          {-3.442f, 0.0f, 0.0f},       {-2.388f, 0.0f, 0.0f},      {-3.161f, 0.469f, -1.202f},
          {-4.141f, -0.022f, -1.091f}, {-2.757f, 0.0f, 0.0f},      {-1.742f, 0.0f, 0.0f},
          {2.792f, 5.108f, 0.0f},      {13.208f, 0.0f, 0.0f},      {26.5f, 0.0f, 0.0f},
          {26.0f, 0.0f, 0.0f},         {2.489f, 0.19f, 3.121f},    {3.683f, 0.0f, 0.0f},
          {2.558f, 0.0f, 0.0f},        {3.224f, 0.508f, 1.978f},   {5.217f, -0.091f, 0.999f},
          {3.619f, 0.0f, 0.0f},        {2.052f, 0.0f, 0.0f},       {3.382f, 0.517f, 0.757f},
          {5.174f, -0.084f, 0.314f},   {3.949f, 0.0f, 0.0f},       {2.476f, 0.0f, 0.0f},
          {3.365f, 0.538f, -0.129f},   {4.635f, -0.022f, -0.479f}, {3.442f, 0.0f, 0.0f},
          {2.388f, 0.0f, 0.0f},        {3.161f, 0.469f, -1.202f},  {4.141f, -0.022f, -1.091f},
          {2.757f, 0.0f, 0.0f},        {1.742f, 0.0f, 0.0f}}},
    };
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
