// Maps the Axis bones onto a target skeleton, in this order of trust:
//   1. a humanoid table the file carries (VRM humanBones, a BoneMap from Godot's import dock),
//      given as SkeletonProfileHumanoid names -> target bone names;
//   2. exact Axis names;
//   3. what the names say: SkeletonProfileHumanoid, Mixamo (mixamorig:LeftArm), Unity / VRM
//      humanoid, Blender conventions (upper_arm.L, thigh_r), UE (spine_01, clavicle_l);
//   4. the structure: the spine is whatever lies between the hips and the neck, spread over the
//      Axis spine bones by order; the neck chain runs from the neck to the head; fingers are
//      chains counted from the hand whatever their numbering (0-2, 1-3, 2-4), with or without
//      metacarpals, and a leaf (`_end`, `Tip`, `Nub`, or a childless bone past the Axis finger's
//      length) is a tip, never a phalanx; a limb bone whose name gives no side takes the side of
//      its nearest sided ancestor, else the side of the body its rest position lies on.
// Every Axis bone's decision is reported (how, and why).
#pragma once

#include "bone_mapping.h"
#include "target_skeleton.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace axis {

enum class AutoMapHow {
    Table,     // the humanoid table the file carries
    Name,      // the target name says it (an Axis name, a known convention)
    Structure, // the hierarchy says it (chain order, side of the body)
    LeftOut,   // not mapped
};

struct AutoMapDecision {
    int source = -1; // Axis bone
    int target = -1; // target bone, -1 when left out
    AutoMapHow how = AutoMapHow::LeftOut;
    std::string why;
};

// A humanoid table carried by the file: SkeletonProfileHumanoid bone names (Hips, LeftUpperArm,
// LeftThumbMetacarpal, LeftIndexProximal ...) -> target bone names, and where it came from.
struct HumanoidTable {
    std::string origin; // e.g. "VRM 0.x humanBones", "BoneMap (import dock)"
    std::vector<std::pair<std::string, std::string>> bones;
};

struct AutoMapResult {
    BoneMapping mapping;
    // Confidence per source bone: 1 the exact Axis name or the file's table, 0.9 a known synonym,
    // 0.8 matched by structure (position along a chain, side of the body), 0 unmapped.
    std::array<float, kBoneCount> score{};
    std::vector<int> unmapped_source; // source bones with no target
    std::vector<int> unmapped_target; // target bones no source drives
    // One per Axis bone, in Axis order.
    std::vector<AutoMapDecision> decisions;
    // Target bones deliberately left out (finger tips, table entries naming no bone ...) and why.
    std::vector<std::pair<int, std::string>> target_notes;
    std::string table_origin; // the table used, "" for none
    int from_table = 0, by_name = 0, by_structure = 0;
};

const char* auto_map_how_name(AutoMapHow how); // "humanoid table", "name", "structure", "left out"

// Never maps one target bone twice.
AutoMapResult auto_map(SkeletonKind kind, const TargetSkeleton& target, const HumanoidTable* table = nullptr);

} // namespace axis
