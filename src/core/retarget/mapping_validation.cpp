#include "mapping_validation.h"

#include "bone_mask.h"

namespace axis {

const std::vector<std::string_view>& required_bones() {
    static const std::vector<std::string_view> bones = {
        "Hips",     "Spine",    "Head",         "LeftArm",   "LeftForeArm",
        "LeftHand", "RightArm", "RightForeArm", "RightHand", "LeftUpLeg",
        "LeftLeg",  "LeftFoot", "RightUpLeg",   "RightLeg",  "RightFoot",
    };
    return bones;
}

std::vector<std::string_view> axis_bone_names(SkeletonKind kind, uint32_t groups) {
    std::vector<std::string_view> names;
    const BoneTable& table = bone_table(kind);
    for (int i = 0; i < kBoneCount; ++i) {
        if ((uint32_t(bone_group(i)) & groups) != 0) {
            names.push_back(table.names[size_t(i)]);
        }
    }
    return names;
}

std::string_view skeleton_kind_name(SkeletonKind kind) {
    return kind == SkeletonKind::AxisNeuron ? "Axis Neuron" : "Axis Studio";
}

std::string skeleton_kind_mismatch(SkeletonKind mapped_for, SkeletonKind streamed) {
    if (mapped_for == streamed) {
        return {};
    }
    return "the bone map was made for the " + std::string(skeleton_kind_name(mapped_for)) +
           " skeleton but the receiver streams " + std::string(skeleton_kind_name(streamed)) +
           ": bones only one of them has (Neck1, Spine3) are not driven; map the rig again.";
}

namespace {

std::string quoted(std::string_view s) {
    return "\"" + std::string(s) + "\"";
}

bool is_ancestor(const TargetSkeleton& target, int ancestor, int bone) {
    int guard = 0;
    for (int p = target.parents[size_t(bone)]; p >= 0 && guard <= target.size();
         p = target.parents[size_t(p)], ++guard) {
        if (p == ancestor) {
            return true;
        }
    }
    return false;
}

} // namespace

std::vector<std::string> validate_mapping(SkeletonKind kind, const std::vector<MappingEntry>& map,
                                          const TargetSkeleton* target, std::string_view target_name) {
    std::vector<std::string> problems;
    const BoneTable& table = bone_table(kind);
    std::vector<const std::string*> target_name_of(kBoneCount, nullptr);
    for (const MappingEntry& e : map) {
        const int s = find_bone(kind, e.axis_bone);
        if (s < 0) {
            problems.push_back(quoted(e.axis_bone) + " is not a bone of the source skeleton.");
        } else if (!e.target_bone.empty()) {
            target_name_of[size_t(s)] = &e.target_bone;
        }
    }
    for (std::string_view required : required_bones()) {
        const int s = find_bone(kind, required);
        if (s < 0 || target_name_of[size_t(s)] == nullptr) {
            problems.push_back("Required bone " + quoted(required) + " is not mapped.");
        }
    }
    if (target == nullptr) {
        return problems;
    }
    std::vector<int> used_by(size_t(target->size()), -1);
    std::vector<int> target_of(kBoneCount, -1);
    for (int s = 0; s < kBoneCount; ++s) {
        if (target_name_of[size_t(s)] == nullptr) {
            continue;
        }
        const std::string& name = *target_name_of[size_t(s)];
        const int t = target->find(name);
        if (t < 0) {
            problems.push_back(quoted(table.names[size_t(s)]) + " maps to " + quoted(name) +
                               ", which is not a bone of " + std::string(target_name) + ".");
            continue;
        }
        if (used_by[size_t(t)] >= 0) {
            problems.push_back("Target bone " + quoted(name) + " is used twice (by " +
                               quoted(table.names[size_t(used_by[size_t(t)])]) + " and " +
                               quoted(table.names[size_t(s)]) + ").");
            continue;
        }
        used_by[size_t(t)] = s;
        target_of[size_t(s)] = t;
    }
    // A mapped Axis bone's nearest mapped Axis ancestor must drive an ancestor of its target bone,
    // or motion would be applied in the wrong order.
    for (int s = 1; s < kBoneCount; ++s) {
        const int t = target_of[size_t(s)];
        if (t < 0) {
            continue;
        }
        int a = table.parents[size_t(s)];
        while (a >= 0 && target_of[size_t(a)] < 0) {
            a = table.parents[size_t(a)];
        }
        if (a < 0) {
            continue;
        }
        const int ta = target_of[size_t(a)];
        if (!is_ancestor(*target, ta, t)) {
            problems.push_back("Broken parent order: " + quoted(target->names[size_t(t)]) + " (" +
                               std::string(table.names[size_t(s)]) + ") is not below " +
                               quoted(target->names[size_t(ta)]) + " (" +
                               std::string(table.names[size_t(a)]) + ").");
        }
    }
    return problems;
}

} // namespace axis
