#include "sim_prop.h"

#include "core/protocol/bone_table.h"

namespace axis {

void simulate_gen_c_sections(const SkeletonPose& pose, GenCSections& out) {
    const BoneTable& table = bone_table(SkeletonKind::AxisStudio);
    std::array<glm::quat, kBoneCount> rot;
    std::array<glm::vec3, kBoneCount> pos;
    pose.global(table, rot, pos);
    static const int hand = find_bone(SkeletonKind::AxisStudio, "RightHand");
    static const int feet[2][2] = {{find_bone(SkeletonKind::AxisStudio, "RightFoot"), 3},
                                   {find_bone(SkeletonKind::AxisStudio, "LeftFoot"), 6}};
    out.clear();
    RigidBody& stick = out.rigid[0];
    stick.id = kSimPropId;
    stick.studio_bone = 10; // right hand
    stick.status = 0;
    stick.rotation = rot[size_t(hand)];
    stick.position = pos[size_t(hand)] + rot[size_t(hand)] * kSimPropOffset;
    out.rigid_count = out.rigid_total = 1;
    out.has_grounding = true;
    for (const auto& foot : feet) {
        if (pos[size_t(foot[0])].y < 12.0f) {
            out.grounded_bits[0] |= uint64_t(1) << foot[1];
            ++out.grounded_total;
        }
    }
}

} // namespace axis
