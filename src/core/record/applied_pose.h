// AppliedPose: one stream frame as a rig shows it, the record a recorder keeps. Built by the
// driving modifier (its retargeter, its rig) from a PerformerFrame, so the recorder needs nothing
// else from it.
#pragma once

#include "core/protocol/timecode.h"
#include "core/retarget/target_skeleton.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace axis {

struct AppliedPose {
    const TargetSkeleton* skeleton = nullptr; // the rig the pose is for (names, parents)
    uint64_t setup_revision = 0;              // changes when the rig or the mapping is rebuilt
    double time_s = 0;                        // stream time: the frame's receive time, steady clock
    uint32_t frame_index = 0;
    std::optional<Timecode> timecode;
    TargetPose pose;                       // every bone of the rig, local to its parent
    std::vector<uint8_t> carries_position; // per bone: 1 when the pose sets its position

    std::vector<int> position_bones() const {
        std::vector<int> bones;
        for (size_t b = 0; b < carries_position.size(); ++b) {
            if (carries_position[b]) {
                bones.push_back(int(b));
            }
        }
        return bones;
    }
};

} // namespace axis
