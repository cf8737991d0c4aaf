// A recorded take: per-bone rotation and position tracks as plain (time, value) arrays, which the
// Godot layer copies into an Animation's rotation_3d / position_3d tracks.
#pragma once

#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace axis {

struct RotationKey {
    float time; // seconds from the start of the take
    glm::quat value;
};

struct PositionKey {
    float time;
    glm::vec3 value; // metres, local to the parent bone
};

struct BoneTrack {
    std::string bone;
    std::vector<RotationKey> rotation; // local to the parent; empty when not recorded
    std::vector<PositionKey> position;
};

// Frames missing between two recorded ones, from the stream's frame_index.
struct FrameGap {
    uint32_t last_index; // frame_index before the gap
    uint32_t next_index; // frame_index after it
    float time;          // take time of the frame after the gap
    uint32_t missing() const { return next_index - last_index - 1; }
};

struct Take {
    std::vector<BoneTrack> tracks;
    float length = 0; // seconds
    int frame_count = 0;
    std::vector<FrameGap> gaps;
};

} // namespace axis
