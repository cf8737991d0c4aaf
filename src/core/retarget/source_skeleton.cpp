#include "source_skeleton.h"

#include "axis_space.h"

namespace axis {

SourceSkeleton SourceSkeleton::standard(SkeletonKind kind, RotationOrder order) {
    const BoneTable& table = bone_table(kind);
    SourceSkeleton s;
    s.kind = kind;
    s.order = order;
    for (int i = 0; i < kBoneCount; ++i) {
        s.parents[size_t(i)] = table.parents[size_t(i)];
        s.rest_offsets[size_t(i)] = axis_to_godot_position(table.rest_offsets[size_t(i)]);
    }
    return s;
}

bool SourceSkeleton::set_from_bvh(const BvhFile& file, std::string* error) {
    const BoneTable& table = bone_table(kind);
    std::array<glm::vec3, kBoneCount> offsets;
    for (int i = 0; i < kBoneCount; ++i) {
        int j = file.find_joint(table.names[size_t(i)]);
        if (j < 0) {
            if (error) {
                *error = "BVH has no joint " + std::string(table.names[size_t(i)]);
            }
            return false;
        }
        int want = table.parents[size_t(i)];
        int got = file.joints[size_t(j)].parent;
        bool ok =
            want < 0 ? got < 0 : (got >= 0 && file.joints[size_t(got)].name == table.names[size_t(want)]);
        if (!ok) {
            if (error) {
                *error = "BVH joint " + std::string(table.names[size_t(i)]) + " has a different parent";
            }
            return false;
        }
        offsets[size_t(i)] = axis_to_godot_position(file.joints[size_t(j)].offset);
    }
    rest_offsets = offsets;
    parents = table.parents;
    return true;
}

} // namespace axis
