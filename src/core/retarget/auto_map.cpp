#include "auto_map.h"

#include "forward_kinematics.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <glm/geometric.hpp>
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
    int finger = -1;         // 0 thumb, 1 index, 2 middle, 3 ring, 4 pinky
    int rank = 0;            // order along a chain (segment number, metacarpal 0 ... distal 3)
    bool tip = false;        // the name says end / tip / nub
    bool metacarpal = false; // the name says metacarpal (or numbers it 0)
    bool numbered = false;   // the name carries a segment number or word
    bool table = false;      // from the file's humanoid table, not the name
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
    r.tip = tip;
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
        if (!finger_core.empty()) {
            return r;
        }
        // Numbers and tips are read in the chain (Mixamo's LeftHandIndex4 is its end, a rig's
        // Index4.L its last phalanx when Index4.L_end follows): see finger_chain().
        r.kind = Kind::Finger;
        r.finger = finger;
        r.metacarpal = metacarpal; // a number 0 is one only in a chain of four (finger chains)
        r.numbered = metacarpal || segment_word >= 0 || number >= 0;
        r.rank = metacarpal ? 0 : segment_word >= 0 ? segment_word : number >= 0 ? number : 1;
        return r;
    }
    if (tip || metacarpal || segment_word >= 0) {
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
    // A limb without a side keeps its kind: the side comes from the structure (auto_map step 2).
    if (r.kind == Kind::Unknown || (centre && r.side != Side::None)) {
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

// Depth of each bone, and whether `a` is an ancestor of `b`.
int depth(const TargetSkeleton& t, int b) {
    int d = 0;
    for (int p = t.parents[size_t(b)]; p >= 0 && d <= t.size(); p = t.parents[size_t(p)]) {
        ++d;
    }
    return d;
}

bool is_ancestor(const TargetSkeleton& t, int a, int b) {
    int guard = 0;
    for (int p = t.parents[size_t(b)]; p >= 0 && guard <= t.size(); p = t.parents[size_t(p)], ++guard) {
        if (p == a) {
            return true;
        }
    }
    return false;
}

// Bones strictly between `top` (an ancestor) and `bottom`, from the top down; empty when `top`
// is not an ancestor.
std::vector<int> between(const TargetSkeleton& t, int top, int bottom) {
    std::vector<int> path;
    if (!is_ancestor(t, top, bottom)) {
        return path;
    }
    for (int p = t.parents[size_t(bottom)]; p >= 0 && p != top; p = t.parents[size_t(p)]) {
        path.push_back(p);
    }
    std::reverse(path.begin(), path.end());
    return path;
}

const char* ordinal(int k) {
    static const char* const names[] = {"1st", "2nd", "3rd", "4th", "5th", "6th", "7th", "8th"};
    return k >= 0 && k < 8 ? names[k] : "nth";
}

} // namespace

const char* auto_map_how_name(AutoMapHow how) {
    switch (how) {
    case AutoMapHow::Table:
        return "humanoid table";
    case AutoMapHow::Name:
        return "name";
    case AutoMapHow::Structure:
        return "structure";
    case AutoMapHow::LeftOut:
        break;
    }
    return "left out";
}

AutoMapResult auto_map(SkeletonKind kind, const TargetSkeleton& target, const HumanoidTable* table) {
    AutoMapResult res;
    const BoneTable& axis_table = bone_table(kind);
    const int n = target.size();
    res.decisions.resize(kBoneCount);
    for (int s = 0; s < kBoneCount; ++s) {
        res.decisions[size_t(s)].source = s;
    }
    std::vector<bool> used(size_t(n), false);
    auto assign = [&](int s, int t, AutoMapHow how, const std::string& why) {
        if (s < 0 || t < 0 || t >= n || used[size_t(t)] || res.mapping.target[size_t(s)] >= 0) {
            return false;
        }
        res.mapping.target[size_t(s)] = t;
        const bool exact = target.names[size_t(t)] == axis_table.names[size_t(s)];
        res.score[size_t(s)] = how == AutoMapHow::Table || exact ? 1.0f
                               : how == AutoMapHow::Name         ? 0.9f
                                                                 : 0.8f;
        used[size_t(t)] = true;
        res.decisions[size_t(s)] = {s, t, how, exact && how != AutoMapHow::Table ? "the Axis name" : why};
        return true;
    };
    auto bone = [&](const std::string& name) { return find_bone(kind, name); };
    auto side_name = [](Side s) { return s == Side::Left ? "Left" : "Right"; };

    // What each target bone is: the file's table first, else its name.
    std::vector<Parsed> parsed(static_cast<size_t>(n));
    std::vector<int> depths(static_cast<size_t>(n));
    for (int t = 0; t < n; ++t) {
        parsed[size_t(t)] = parse_name(target.names[size_t(t)]);
        depths[size_t(t)] = depth(target, t);
    }
    if (table != nullptr && !table->bones.empty()) {
        res.table_origin = table->origin;
        for (int t = 0; t < n; ++t) {
            parsed[size_t(t)] = Parsed{}; // the table names every bone it knows; the others are no guess
            parsed[size_t(t)].tip = parse_name(target.names[size_t(t)]).tip;
        }
        for (const auto& [role, name] : table->bones) {
            // An import that retargets (Godot's BoneMap) renames the bones to their roles after an
            // importer read the table: the bone then has the role's name.
            int t = target.find(name);
            if (t < 0) {
                t = target.find(role);
            }
            if (t < 0) {
                continue;
            }
            Parsed p = parse_name(role);
            if (p.kind == Kind::Unknown) {
                res.target_notes.push_back({t, table->origin + " role " + role + " has no Axis bone"});
                continue;
            }
            p.table = true;
            parsed[size_t(t)] = p;
        }
    }
    const std::string by_table = table ? "from the " + table->origin : std::string();
    auto how_of = [&](int t) { return parsed[size_t(t)].table ? AutoMapHow::Table : AutoMapHow::Name; };
    auto named_why = [&](int t, const std::string& what) {
        return parsed[size_t(t)].table ? by_table : "the name says " + what;
    };

    // 1. Exact Axis names, except where the file's table names that role, and except the spine and
    // neck chains, which the structure decides (a rig's "Spine" may be the second bone of four).
    const bool have_table = !res.table_origin.empty();
    for (int s = 0; s < kBoneCount && !have_table; ++s) {
        const std::string_view an = axis_table.names[size_t(s)];
        if (an.substr(0, 5) == "Spine" || an.substr(0, 4) == "Neck") {
            continue;
        }
        assign(s, target.find(an), AutoMapHow::Name, "the Axis name");
    }

    // Rest positions (skeleton space), for the side of the body.
    std::vector<glm::vec3> pos(static_cast<size_t>(n), glm::vec3(0));
    {
        std::vector<int> order;
        if (target.processing_order(order)) {
            TargetPose rest;
            rest.resize(n);
            rest.local = target.rests;
            forward_kinematics(target, order, rest);
            for (int t = 0; t < n; ++t) {
                pos[size_t(t)] = rest.global[size_t(t)].position;
            }
        }
    }

    // 2. Sides the names do not give: the nearest sided ancestor's (a finger under the left hand),
    // else the side of the body, from the rest position against the hips.
    auto is_limb = [](Kind k) {
        return k != Kind::Unknown && k != Kind::Hips && k != Kind::Spine && k != Kind::Neck &&
               k != Kind::Head;
    };
    std::vector<std::string> side_why(static_cast<size_t>(n));
    {
        int hips = -1;
        for (int t = 0; t < n; ++t) {
            if (parsed[size_t(t)].kind == Kind::Hips &&
                (hips < 0 || depths[size_t(t)] < depths[size_t(hips)])) {
                hips = t;
            }
        }
        // The character's left: from bones whose names give a side, else up x forward with up from
        // the hips to the head and forward from the feet to the toes.
        glm::vec3 left(0);
        for (int t = 0; t < n; ++t) {
            const Parsed& p = parsed[size_t(t)];
            if (hips >= 0 && is_limb(p.kind) && p.side != Side::None) {
                left += (p.side == Side::Left ? 1.0f : -1.0f) * (pos[size_t(t)] - pos[size_t(hips)]);
            }
        }
        if (glm::length(left) < 1e-9f && hips >= 0) {
            glm::vec3 up(0), forward(0);
            for (int t = 0; t < n; ++t) {
                if (parsed[size_t(t)].kind == Kind::Head) {
                    up = pos[size_t(t)] - pos[size_t(hips)];
                }
                const int p = target.parents[size_t(t)];
                if (p >= 0 && parsed[size_t(p)].kind == Kind::Foot) {
                    forward += pos[size_t(t)] - pos[size_t(p)];
                }
            }
            if (glm::length(forward) < 1e-9f) {
                forward = glm::vec3(0, 0, 1); // the glTF convention
            }
            left = glm::cross(up, forward);
        }
        for (int t = 0; t < n; ++t) {
            Parsed& p = parsed[size_t(t)];
            if (!is_limb(p.kind) || p.side != Side::None) {
                continue;
            }
            for (int a = target.parents[size_t(t)]; a >= 0 && p.side == Side::None;
                 a = target.parents[size_t(a)]) {
                if (is_limb(parsed[size_t(a)].kind) && parsed[size_t(a)].side != Side::None) {
                    p.side = parsed[size_t(a)].side;
                    side_why[size_t(t)] = std::string("side of its ancestor ") + target.names[size_t(a)];
                }
            }
            if (p.side == Side::None && hips >= 0 && glm::length(left) > 1e-9f) {
                const float x = glm::dot(pos[size_t(t)] - pos[size_t(hips)], glm::normalize(left));
                if (std::fabs(x) > 1e-6f) {
                    p.side = x > 0 ? Side::Left : Side::Right;
                    side_why[size_t(t)] = std::string("on the body's ") + (x > 0 ? "left" : "right");
                }
            }
        }
    }
    auto limb_how = [&](int t) { return side_why[size_t(t)].empty() ? how_of(t) : AutoMapHow::Structure; };
    auto limb_why = [&](int t, const std::string& what) {
        const std::string base = named_why(t, what);
        return side_why[size_t(t)].empty() ? base
                                           : base + ", side by structure (" + side_why[size_t(t)] + ")";
    };

    // 3. Single bones: the shallowest candidate (a twist or helper bone sits deeper).
    struct Single {
        Kind kind;
        const char* axis; // Axis name without the side
        const char* what;
    };
    static const Single singles[] = {{Kind::Hips, "Hips", "hips"},
                                     {Kind::Head, "Head", "head"},
                                     {Kind::Shoulder, "Shoulder", "shoulder"},
                                     {Kind::Arm, "Arm", "upper arm"},
                                     {Kind::ForeArm, "ForeArm", "forearm"},
                                     {Kind::Hand, "Hand", "hand"},
                                     {Kind::UpLeg, "UpLeg", "thigh"},
                                     {Kind::Leg, "Leg", "shin"},
                                     {Kind::Foot, "Foot", "foot"}};
    for (const Single& sg : singles) {
        const bool centre = sg.kind == Kind::Hips || sg.kind == Kind::Head;
        for (Side side : {Side::Left, Side::Right}) {
            if (centre && side == Side::Right) {
                break;
            }
            const int s = bone(centre ? std::string(sg.axis) : std::string(side_name(side)) + sg.axis);
            if (s < 0 || res.mapping.target[size_t(s)] >= 0) {
                continue;
            }
            const Side want = centre ? Side::None : side;
            int best = -1;
            for (int t = 0; t < n; ++t) {
                const Parsed& p = parsed[size_t(t)];
                if (used[size_t(t)] || p.kind != sg.kind || p.side != want) {
                    continue;
                }
                if (best < 0 || (p.table && !parsed[size_t(best)].table) ||
                    (p.table == parsed[size_t(best)].table && depths[size_t(t)] < depths[size_t(best)])) {
                    best = t;
                }
            }
            if (best >= 0) {
                const std::string what =
                    centre ? sg.what : std::string(side == Side::Left ? "left " : "right ") + sg.what;
                assign(s, best, centre ? how_of(best) : limb_how(best),
                       centre ? named_why(best, what) : limb_why(best, what));
            }
        }
    }

    // 4. Spine and neck by structure: the bones between the hips and the neck, and from the neck
    // to the head. Without a neck, the spine ends where the arms meet.
    std::vector<int> spine = {bone("Spine"), bone("Spine1"), bone("Spine2")};
    if (kind == SkeletonKind::AxisNeuron) {
        spine.push_back(bone("Spine3"));
    }
    std::vector<int> neck = {bone("Neck")};
    if (kind == SkeletonKind::AxisStudio) {
        neck.push_back(bone("Neck1"));
    }
    const int hips = res.mapping.target[size_t(bone("Hips"))];
    const int head = res.mapping.target[size_t(bone("Head"))];
    // Candidate slots -> chain bones, bottom first: all when they fit, else spread with the top
    // bone on the top slot (the shoulders hang from it).
    auto spread = [&](const std::vector<int>& slots, const std::vector<int>& chain, const std::string& what,
                      Kind name_kind) {
        const size_t m = slots.size(), c = chain.size();
        for (size_t i = 0; i < c; ++i) {
            size_t slot = i;
            if (c > m) {
                // chain bone i goes to the slot whose spread index it is; others stay unmapped
                bool hit = false;
                for (size_t k = 0; k < m; ++k) {
                    if (size_t(std::lround(double(k) * double(c - 1) / double(m - 1 == 0 ? 1 : m - 1))) ==
                        i) {
                        slot = k;
                        hit = true;
                    }
                }
                if (!hit) {
                    res.target_notes.push_back(
                        {chain[i], "between " + what +
                                       ": more bones than Axis has, its motion comes from its neighbours"});
                    continue;
                }
            }
            const int t = chain[i];
            const Parsed& p = parsed[size_t(t)];
            const std::string where =
                std::string(ordinal(int(i))) + " of " + std::to_string(c) + " bones " + what;
            if (p.kind == name_kind) {
                assign(slots[slot], t, how_of(t),
                       p.table ? by_table + " (" + where + ")" : "the name, " + where);
            } else {
                assign(slots[slot], t, AutoMapHow::Structure, where);
            }
        }
    };
    int neck_top = -1;
    if (hips >= 0) {
        for (int t = 0; t < n; ++t) {
            const Parsed& p = parsed[size_t(t)];
            if (p.kind == Kind::Neck && is_ancestor(target, hips, t) &&
                (neck_top < 0 || (p.table && !parsed[size_t(neck_top)].table) ||
                 (p.table == parsed[size_t(neck_top)].table &&
                  depths[size_t(t)] < depths[size_t(neck_top)]))) {
                neck_top = t;
            }
        }
    }
    std::vector<int> spine_chain, neck_chain;
    if (neck_top >= 0) {
        spine_chain = between(target, hips, neck_top);
        neck_chain = {neck_top};
        if (head >= 0) {
            for (int t : between(target, neck_top, head)) {
                neck_chain.push_back(t);
            }
        }
    } else if (hips >= 0 && head >= 0) {
        // The spine's top: the lowest bone above the head that both arms (or shoulders) hang from.
        int top = -1;
        const int la = res.mapping.target[size_t(bone("LeftShoulder"))] >= 0
                           ? res.mapping.target[size_t(bone("LeftShoulder"))]
                           : res.mapping.target[size_t(bone("LeftArm"))];
        const int ra = res.mapping.target[size_t(bone("RightShoulder"))] >= 0
                           ? res.mapping.target[size_t(bone("RightShoulder"))]
                           : res.mapping.target[size_t(bone("RightArm"))];
        for (int a = target.parents[size_t(head)]; a >= 0 && a != hips; a = target.parents[size_t(a)]) {
            if (la >= 0 && ra >= 0 && is_ancestor(target, a, la) && is_ancestor(target, a, ra)) {
                top = a;
                break;
            }
        }
        if (top >= 0) {
            spine_chain = between(target, hips, top);
            spine_chain.push_back(top);
            neck_chain = between(target, top, head);
        }
    }
    bool clean = !spine_chain.empty();
    for (int t : spine_chain) {
        const Kind k = parsed[size_t(t)].kind;
        clean &= !used[size_t(t)] && (k == Kind::Unknown || k == Kind::Spine);
    }
    for (int t : neck_chain) {
        const Kind k = parsed[size_t(t)].kind;
        clean &= !used[size_t(t)] && (k == Kind::Unknown || k == Kind::Neck || k == Kind::Spine);
    }
    // More bones than Axis has: helpers the names do not call spine (or neck) go first.
    auto drop_helpers = [&](std::vector<int>& chain, size_t slots, Kind k) {
        for (size_t i = chain.size(); i-- > 0 && chain.size() > slots;) {
            if (parsed[size_t(chain[i])].kind != k) {
                res.target_notes.push_back(
                    {chain[i], "a helper in the chain (more bones than Axis has, not named like one)"});
                chain.erase(chain.begin() + std::ptrdiff_t(i));
            }
        }
    };
    if (clean) {
        drop_helpers(spine_chain, spine.size(), Kind::Spine);
        drop_helpers(neck_chain, neck.size(), Kind::Neck);
        spread(spine, spine_chain, "between the hips and the neck", Kind::Spine);
        spread(neck, neck_chain, "from the neck to the head", Kind::Neck);
    } else {
        // No clean chain (a shoulder or a mapped bone in the way): by the order the names give.
        for (auto [slots, k] : {std::pair{spine, Kind::Spine}, std::pair{neck, Kind::Neck}}) {
            std::vector<int> cand;
            for (int t = 0; t < n; ++t) {
                if (!used[size_t(t)] && parsed[size_t(t)].kind == k && parsed[size_t(t)].side == Side::None) {
                    cand.push_back(t);
                }
            }
            std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) {
                return parsed[size_t(a)].rank != parsed[size_t(b)].rank
                           ? parsed[size_t(a)].rank < parsed[size_t(b)].rank
                           : depths[size_t(a)] < depths[size_t(b)];
            });
            size_t next = 0;
            for (int s : slots) {
                while (next < cand.size() && used[size_t(cand[next])]) {
                    ++next;
                }
                if (next < cand.size() && res.mapping.target[size_t(s)] < 0) {
                    const int t = cand[next++];
                    assign(s, t, how_of(t), named_why(t, "its place along the chain"));
                }
            }
        }
    }

    // 5. Fingers: chains counted from the hand.
    static const char* fingers[] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};
    std::vector<int> child_count(static_cast<size_t>(n), 0);
    for (int t = 0; t < n; ++t) {
        if (target.parents[size_t(t)] >= 0) {
            ++child_count[size_t(target.parents[size_t(t)])];
        }
    }
    for (Side side : {Side::Left, Side::Right}) {
        const std::string sn = side_name(side);
        const int hand = res.mapping.target[size_t(bone(sn + "Hand"))];
        for (int f = 0; f < 5; ++f) {
            std::vector<int> slots; // metacarpal (or Thumb1), proximal, intermediate, distal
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
            if (hand < 0) {
                continue;
            }
            // The finger's bones below the hand, shallowest first, kept while each hangs below the last.
            std::vector<int> cand;
            for (int t = 0; t < n; ++t) {
                const Parsed& p = parsed[size_t(t)];
                if (!used[size_t(t)] && p.kind == Kind::Finger && p.finger == f &&
                    (p.side == side || p.side == Side::None) && is_ancestor(target, hand, t)) {
                    cand.push_back(t);
                }
            }
            std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) {
                return depths[size_t(a)] != depths[size_t(b)]
                           ? depths[size_t(a)] < depths[size_t(b)]
                           : parsed[size_t(a)].rank < parsed[size_t(b)].rank;
            });
            std::vector<int> chain;
            for (int t : cand) {
                if (chain.empty() || is_ancestor(target, chain.back(), t)) {
                    chain.push_back(t);
                }
            }
            // Tips: named ones, then a childless end past the Axis finger's length.
            while (!chain.empty() && parsed[size_t(chain.back())].tip) {
                res.target_notes.push_back(
                    {chain.back(), "a tip (the name says end / tip / nub), never a phalanx"});
                chain.pop_back();
            }
            // A metacarpal by name, or numbered 0 in a chain of four (0-3); 0-2 are phalanges.
            const bool metacarpal =
                !chain.empty() &&
                (parsed[size_t(chain[0])].metacarpal ||
                 (chain.size() >= 4 && parsed[size_t(chain[0])].numbered &&
                  parsed[size_t(chain[0])].rank == 0 && parsed[size_t(chain[1])].rank == 1));
            // Axis's finger: metacarpal (Thumb1 for the thumb) + 2 or 3 phalanges.
            const size_t length = f == 0 ? 3 : metacarpal ? 4 : 3;
            if (chain.size() > length && child_count[size_t(chain.back())] == 0) {
                res.target_notes.push_back(
                    {chain.back(),
                     "a tip: the childless end of a chain longer than the Axis finger, never a phalanx"});
                chain.pop_back();
            }
            // Without a metacarpal a finger starts at Axis's first phalanx, not at the InHand bone;
            // four bones below the hand (no tip) start with a metacarpal.
            size_t first = 0;
            if (f != 0 && !metacarpal && chain.size() < 4) {
                first = 1;
            }
            const std::string chain_what =
                std::string(side == Side::Left ? "left " : "right ") +
                (f == 0                               ? "thumb"
                 : std::string(fingers[f]) == "Pinky" ? "little finger"
                                                      : std::string(fingers[f]) + " finger");
            for (size_t i = 0; i < chain.size() && first + i < slots.size(); ++i) {
                const int t = chain[i];
                const Parsed& p = parsed[size_t(t)];
                const int slot_number = int(first + i); // 0 metacarpal, 1..3 phalanges
                const std::string where =
                    std::string(ordinal(int(i))) + " bone of the " + chain_what + " from the hand";
                // The name's number is the slot's (a thumb's metacarpal is Thumb1; "distal" is the last).
                const int expected = f == 0 ? int(i) + (metacarpal ? 0 : 1) : slot_number;
                const bool name_agrees =
                    p.numbered && (p.rank == expected || (p.rank == 3 && i + 1 == chain.size()));
                if (p.table) {
                    assign(slots[first + i], t, AutoMapHow::Table, by_table);
                } else if (name_agrees && side_why[size_t(t)].empty()) {
                    assign(slots[first + i], t, AutoMapHow::Name, "the name, " + where);
                } else {
                    std::string why = where;
                    if (p.numbered) {
                        why += " (numbered " + std::to_string(p.rank) + ")";
                    }
                    if (!side_why[size_t(t)].empty()) {
                        why += ", side by structure (" + side_why[size_t(t)] + ")";
                    }
                    assign(slots[first + i], t, AutoMapHow::Structure, why);
                }
            }
            for (size_t i = slots.size() - first; i < chain.size(); ++i) {
                res.target_notes.push_back(
                    {chain[i], "past the Axis finger's " + std::to_string(slots.size() - first) + " bones"});
            }
        }
    }

    // Why the others are left out.
    for (int s = 0; s < kBoneCount; ++s) {
        AutoMapDecision& d = res.decisions[size_t(s)];
        if (res.mapping.target[size_t(s)] >= 0) {
            res.from_table += d.how == AutoMapHow::Table;
            res.by_name += d.how == AutoMapHow::Name;
            res.by_structure += d.how == AutoMapHow::Structure;
            continue;
        }
        res.unmapped_source.push_back(s);
        const std::string_view an = axis_table.names[size_t(s)];
        const bool is_spine = an.substr(0, 5) == "Spine", is_neck = an.substr(0, 4) == "Neck";
        if (is_spine && !spine_chain.empty() && clean) {
            d.why = "the rig's spine has " + std::to_string(spine_chain.size()) +
                    " bones; this one's motion goes to the next mapped bone";
        } else if (is_neck && !neck_chain.empty() && clean) {
            d.why = "the rig's neck has " + std::to_string(neck_chain.size()) +
                    " bones; this one's motion goes to the next mapped bone";
        } else if (an.find("InHand") != std::string_view::npos) {
            d.why = "the rig's finger has no metacarpal; its motion goes to the finger";
        } else if (an.find("Hand") != std::string_view::npos && an.size() > 9 &&
                   res.mapping.target[size_t(bone(std::string(an.substr(0, an.find("Hand"))) + "Hand"))] <
                       0) {
            d.why = "the hand is not mapped";
        } else {
            d.why = have_table
                        ? "neither the " + res.table_origin + " nor the rig's names or structure give it"
                        : "no bone of the rig is named or placed like it";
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
