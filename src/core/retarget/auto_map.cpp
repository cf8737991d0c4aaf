#include "auto_map.h"

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

namespace axis {

namespace {

enum class Side { None, Left, Right };

// What a target bone's name says it is.
enum class Kind { Unknown, Hips, Spine, Neck, Head, Shoulder, Arm, ForeArm, Hand, UpLeg, Leg, Foot, Finger };

struct Parsed {
    Kind kind = Kind::Unknown;
    Side side = Side::None;
    int finger = -1; // 0 thumb, 1 index, 2 middle, 3 ring, 4 pinky
    int rank = 0;    // order along a chain (segment number, metacarpal 0 ... distal 3)
};

std::vector<std::string> tokenize(const std::string& name) {
    std::vector<std::string> out;
    std::string cur;
    auto flush = [&] {
        if (!cur.empty()) {
            out.push_back(cur);
            cur.clear();
        }
    };
    for (size_t i = 0; i < name.size(); ++i) {
        unsigned char c = static_cast<unsigned char>(name[i]);
        if (!std::isalnum(c)) {
            flush();
            continue;
        }
        if (!cur.empty()) {
            unsigned char prev = static_cast<unsigned char>(name[i - 1]);
            bool digit_switch = bool(std::isdigit(c)) != bool(std::isdigit(prev));
            bool camel = std::isupper(c) && std::islower(prev);
            bool acronym_end = std::isupper(c) && std::isupper(prev) && i + 1 < name.size() &&
                               std::islower(static_cast<unsigned char>(name[i + 1]));
            if (digit_switch || camel || acronym_end) {
                flush();
            }
        }
        cur.push_back(char(std::tolower(c)));
    }
    flush();
    return out;
}

bool is_number(const std::string& t) {
    return !t.empty() && std::isdigit(static_cast<unsigned char>(t[0]));
}

Parsed parse_name(const std::string& name) {
    Parsed r;
    std::vector<std::string> toks = tokenize(name);
    std::vector<std::string> words;
    int number = -1;
    bool tip = false, metacarpal = false;
    int segment_word = -1;
    for (size_t i = 0; i < toks.size(); ++i) {
        const std::string& t = toks[i];
        // Rig prefixes: mixamorig / mixamorig1, VRM J_Bip_C_, Bip01, DEF- / ORG- / MCH-, CC_Base_.
        if (t == "mixamorig" || t == "bip" || t == "bip01" || t == "def" || t == "org" || t == "mch" ||
            t == "cc" || t == "base" || t == "armature" || (t == "j" && i == 0) || (t == "c" && i <= 2)) {
            if (i + 1 < toks.size() && is_number(toks[i + 1]) && (t == "mixamorig" || t == "bip")) {
                ++i;
            }
            continue;
        }
        if (t == "left" || t == "l") {
            r.side = Side::Left;
            continue;
        }
        if (t == "right" || t == "r") {
            r.side = Side::Right;
            continue;
        }
        if (is_number(t)) {
            number = std::atoi(t.c_str());
            continue;
        }
        if (t == "end" || t == "tip" || t == "nub" || t == "top") {
            tip = true;
            continue;
        }
        if (t == "metacarpal" || t == "carpal" || t == "in") {
            metacarpal = true;
            continue;
        }
        if (t == "proximal") {
            segment_word = 1;
            continue;
        }
        if (t == "intermediate") {
            segment_word = 2;
            continue;
        }
        if (t == "distal") {
            segment_word = 3;
            continue;
        }
        words.push_back(t);
    }
    if (tip) {
        return r;
    }
    std::string core, finger_core;
    int finger = -1;
    for (const std::string& w : words) {
        core += w;
        if (w == "thumb") {
            finger = 0;
        } else if (w == "index" || w == "pointer") {
            finger = 1;
        } else if (w == "middle") {
            finger = 2;
        } else if (w == "ring") {
            finger = 3;
        } else if (w == "pinky" || w == "little" || w == "pinkie") {
            finger = 4;
        } else if (w != "f" && w != "hand") { // rigify's f_index, Mixamo's HandIndex
            finger_core += w;
        }
    }
    if (finger >= 0) {
        if (r.side == Side::None || !finger_core.empty()) {
            return r;
        }
        if (number >= 4) {
            return r; // Mixamo's LeftHandIndex4 is the end of the chain
        }
        r.kind = Kind::Finger;
        r.finger = finger;
        r.rank = metacarpal ? 0 : segment_word >= 0 ? segment_word : number >= 0 ? number : 1;
        return r;
    }
    if (metacarpal || segment_word >= 0) {
        return r;
    }
    struct Syn {
        const char* word;
        Kind kind;
    };
    static const Syn syns[] = {
        {"hips", Kind::Hips},         {"hip", Kind::Hips},         {"pelvis", Kind::Hips},
        {"spine", Kind::Spine},       {"chest", Kind::Spine},      {"upperchest", Kind::Spine},
        {"neck", Kind::Neck},         {"head", Kind::Head},        {"shoulder", Kind::Shoulder},
        {"clavicle", Kind::Shoulder}, {"collar", Kind::Shoulder},  {"collarbone", Kind::Shoulder},
        {"arm", Kind::Arm},           {"upperarm", Kind::Arm},     {"uparm", Kind::Arm},
        {"forearm", Kind::ForeArm},   {"lowerarm", Kind::ForeArm}, {"elbow", Kind::ForeArm},
        {"hand", Kind::Hand},         {"wrist", Kind::Hand},       {"upleg", Kind::UpLeg},
        {"upperleg", Kind::UpLeg},    {"thigh", Kind::UpLeg},      {"leg", Kind::Leg},
        {"lowerleg", Kind::Leg},      {"calf", Kind::Leg},         {"shin", Kind::Leg},
        {"knee", Kind::Leg},          {"foot", Kind::Foot},        {"ankle", Kind::Foot},
    };
    for (const Syn& s : syns) {
        if (core == s.word) {
            r.kind = s.kind;
            break;
        }
    }
    bool centre =
        r.kind == Kind::Hips || r.kind == Kind::Spine || r.kind == Kind::Neck || r.kind == Kind::Head;
    if (r.kind == Kind::Unknown || centre != (r.side == Side::None)) {
        r.kind = Kind::Unknown;
        return r;
    }
    if (r.kind == Kind::Spine) {
        // Spine, Spine1 / Spine.001, Chest, UpperChest: ordered along the chain.
        r.rank = core == "spine" ? (number >= 0 ? number : 0) * 2 : core == "chest" ? 3 : 5;
    } else if (r.kind == Kind::Neck) {
        r.rank = number >= 0 ? number : 0;
    } else if (number >= 2) {
        r.kind = Kind::Unknown; // e.g. a twist or second shoulder bone; leave it to the user
    }
    return r;
}

int depth(const TargetSkeleton& t, int b) {
    int d = 0;
    for (int p = t.parents[size_t(b)]; p >= 0 && d <= t.size(); p = t.parents[size_t(p)]) {
        ++d;
    }
    return d;
}

} // namespace

AutoMapResult auto_map(SkeletonKind kind, const TargetSkeleton& target) {
    AutoMapResult res;
    const BoneTable& table = bone_table(kind);
    const int n = target.size();
    std::vector<bool> used(size_t(n), false);
    auto assign = [&](int s, int t, float score) {
        if (s < 0 || t < 0 || used[size_t(t)] || res.mapping.target[size_t(s)] >= 0) {
            return;
        }
        res.mapping.target[size_t(s)] = t;
        res.score[size_t(s)] = score;
        used[size_t(t)] = true;
    };

    // 1. Exact Axis names.
    for (int s = 0; s < kBoneCount; ++s) {
        assign(s, target.find(table.names[size_t(s)]), 1.0f);
    }

    // 2. Everything else by what the name says.
    std::vector<Parsed> parsed(static_cast<size_t>(n));
    std::vector<int> depths(static_cast<size_t>(n));
    for (int t = 0; t < n; ++t) {
        parsed[size_t(t)] = parse_name(target.names[size_t(t)]);
        depths[size_t(t)] = depth(target, t);
    }
    auto side_name = [](Side s) { return s == Side::Left ? "Left" : "Right"; };
    auto bone = [&](std::string name) { return find_bone(kind, name); };

    // Chains: candidates (sorted by rank, then depth) onto source slots in order.
    auto chain = [&](const std::vector<int>& slots, Kind k, Side side, int finger, bool allow_front_gap) {
        std::vector<int> cand;
        for (int t = 0; t < n; ++t) {
            const Parsed& p = parsed[size_t(t)];
            if (!used[size_t(t)] && p.kind == k && p.side == side && p.finger == finger) {
                cand.push_back(t);
            }
        }
        std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) {
            if (parsed[size_t(a)].rank != parsed[size_t(b)].rank) {
                return parsed[size_t(a)].rank < parsed[size_t(b)].rank;
            }
            return depths[size_t(a)] < depths[size_t(b)];
        });
        std::vector<int> free_slots;
        for (int s : slots) {
            if (s >= 0 && res.mapping.target[size_t(s)] < 0) {
                free_slots.push_back(s);
            }
        }
        size_t start = 0;
        // A finger chain without a metacarpal starts at segment 1, not at the Axis InHand bone.
        if (allow_front_gap && !cand.empty() && parsed[size_t(cand[0])].rank > 0 &&
            free_slots.size() == slots.size() && cand.size() < free_slots.size()) {
            start = 1;
        }
        for (size_t i = 0; i < cand.size() && start + i < free_slots.size(); ++i) {
            assign(free_slots[start + i], cand[i], 0.8f);
        }
    };

    std::vector<int> spine = {bone("Spine"), bone("Spine1"), bone("Spine2")};
    if (kind == SkeletonKind::AxisNeuron) {
        spine.push_back(bone("Spine3"));
    }
    chain(spine, Kind::Spine, Side::None, -1, false);
    std::vector<int> neck = {bone("Neck")};
    if (kind == SkeletonKind::AxisStudio) {
        neck.push_back(bone("Neck1"));
    }
    chain(neck, Kind::Neck, Side::None, -1, false);

    struct Single {
        Kind kind;
        const char* axis; // Axis name without the side
    };
    static const Single singles[] = {
        {Kind::Hips, "Hips"},   {Kind::Head, "Head"},       {Kind::Shoulder, "Shoulder"},
        {Kind::Arm, "Arm"},     {Kind::ForeArm, "ForeArm"}, {Kind::Hand, "Hand"},
        {Kind::UpLeg, "UpLeg"}, {Kind::Leg, "Leg"},         {Kind::Foot, "Foot"}};
    for (const Single& sg : singles) {
        bool centre = sg.kind == Kind::Hips || sg.kind == Kind::Head;
        for (Side side : {Side::Left, Side::Right}) {
            if (centre && side == Side::Right) {
                break;
            }
            int s = bone(centre ? std::string(sg.axis) : std::string(side_name(side)) + sg.axis);
            if (s < 0 || res.mapping.target[size_t(s)] >= 0) {
                continue;
            }
            Side want = centre ? Side::None : side;
            int best = -1;
            for (int t = 0; t < n; ++t) {
                if (!used[size_t(t)] && parsed[size_t(t)].kind == sg.kind && parsed[size_t(t)].side == want &&
                    (best < 0 || depths[size_t(t)] < depths[size_t(best)])) {
                    best = t;
                }
            }
            assign(s, best, 0.9f);
        }
    }

    static const char* fingers[] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};
    for (Side side : {Side::Left, Side::Right}) {
        std::string sn = side_name(side);
        for (int f = 0; f < 5; ++f) {
            std::vector<int> slots;
            if (f == 0) {
                for (int k = 1; k <= 3; ++k) {
                    slots.push_back(bone(sn + "HandThumb" + std::to_string(k)));
                }
            } else {
                slots.push_back(bone(sn + "InHand" + fingers[f]));
                for (int k = 1; k <= 3; ++k) {
                    slots.push_back(bone(sn + "Hand" + fingers[f] + std::to_string(k)));
                }
            }
            chain(slots, Kind::Finger, side, f, f != 0);
        }
    }

    for (int s = 0; s < kBoneCount; ++s) {
        if (res.mapping.target[size_t(s)] < 0) {
            res.unmapped_source.push_back(s);
        }
    }
    for (int t = 0; t < n; ++t) {
        if (!used[size_t(t)]) {
            res.unmapped_target.push_back(t);
        }
    }
    return res;
}

} // namespace axis
