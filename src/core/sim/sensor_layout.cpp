#include "sensor_layout.h"

#include "core/protocol/bone_table.h"

#include <array>
#include <string_view>

namespace axis {

bool has_body_sensor(int bone) {
    static const std::array<bool, kBoneCount> sensors = [] {
        std::array<bool, kBoneCount> on{};
        for (std::string_view name :
             {"Hips", "Spine2", "Head", "RightShoulder", "RightArm", "RightForeArm", "RightHand",
              "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "RightUpLeg", "RightLeg", "RightFoot",
              "LeftUpLeg", "LeftLeg", "LeftFoot"}) {
            on[size_t(find_bone(SkeletonKind::AxisStudio, name))] = true;
        }
        return on;
    }();
    return bone >= 0 && bone < kBoneCount && sensors[size_t(bone)];
}

} // namespace axis
