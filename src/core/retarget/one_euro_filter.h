// One-Euro filter (Casiez, Roussel, Vogel 2012): a low-pass whose cutoff rises with speed, so slow
// motion loses its jitter and fast motion keeps little lag. Opt-in; the default is no filtering.
#pragma once

#include "source_pose.h"

#include <array>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace axis {

struct OneEuroParams {
    float min_cutoff = 1.0f; // Hz: the cutoff at rest; lower removes more jitter, adds more lag
    float beta = 0.0f;       // cutoff increase per unit of speed (units/s, radians/s for rotations)
    float d_cutoff = 1.0f;   // Hz: cutoff of the speed estimate
};

class OneEuroVec3 {
  public:
    glm::vec3 filter(const glm::vec3& x, double time_s, const OneEuroParams& p);
    void reset() { primed_ = false; }

  private:
    bool primed_ = false;
    double last_time_ = 0;
    glm::vec3 x_{0}, dx_{0};
};

// Quaternion-safe: the speed is the angular velocity of the rotation change and the smoothing step is
// a slerp on the shorter arc, so the sign ambiguity of q / -q never makes it jump.
class OneEuroQuat {
  public:
    glm::quat filter(const glm::quat& q, double time_s, const OneEuroParams& p);
    void reset() { primed_ = false; }

  private:
    bool primed_ = false;
    double last_time_ = 0;
    glm::quat q_{1, 0, 0, 0};
    float speed_ = 0;
};

// Filters a source pose's local rotations (every bone) and the Hips position, then reruns FK.
class PoseFilter {
  public:
    OneEuroParams rotation;
    OneEuroParams position;

    void apply(const SourceSkeleton& skeleton, SourcePose& pose, double time_s);
    void reset();
    // The same parameters for rotations and the Hips position, and a fresh start.
    void configure(const OneEuroParams& params) {
        rotation = params;
        position = params;
        reset();
    }

  private:
    std::array<OneEuroQuat, kBoneCount> rotations_;
    OneEuroVec3 hips_;
};

} // namespace axis
