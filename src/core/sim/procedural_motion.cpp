#include "procedural_motion.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

namespace axis {

namespace {

constexpr double kStepPeriod = 1.1;   // seconds per full gait cycle (two steps)
constexpr double kCircleRadius = 200; // cm
constexpr double kSpeed = 110;        // cm/s along the circle

glm::quat axis_angle(float degrees, const glm::vec3& axis) {
    return glm::angleAxis(glm::radians(degrees), axis);
}

// R = Ry * Rx * Rz, angles in degrees: the BVH YXZ convention.
glm::quat yxz(float y, float x, float z) {
    return axis_angle(y, {0, 1, 0}) * axis_angle(x, {1, 0, 0}) * axis_angle(z, {0, 0, 1});
}

} // namespace

void procedural_walk(double seconds, int avatar, SkeletonPose& out) {
    const BoneTable& table = bone_table(SkeletonKind::AxisStudio);
    for (int i = 0; i < kBoneCount; ++i) {
        out.offset[size_t(i)] = table.rest_offsets[size_t(i)];
        out.rotation[size_t(i)] = glm::quat(1, 0, 0, 0);
    }
    const double phase = 2 * glm::pi<double>() * (seconds / kStepPeriod + 0.23 * avatar);
    const float s = float(std::sin(phase));
    const float c = float(std::cos(phase));
    const float s2 = float(std::cos(2 * phase));
    // The feet trail the hip swing because of the knee bend; the arms follow the feet.
    const float arm = float(std::sin(phase - 0.45));

    // Hips: forward along a circle, heading = tangent (yaw about +Y), a little bob and sway.
    const double heading = kSpeed / kCircleRadius * seconds + 0.7 * avatar;
    const float hips_y = table.rest_offsets[0].y;
    out.offset[0] = glm::vec3(float(kCircleRadius * (1 - std::cos(heading)) + 300.0 * avatar),
                              hips_y - 2.0f + 2.0f * s2, float(kCircleRadius * std::sin(heading)));
    out.rotation[0] = yxz(float(glm::degrees(heading)) + 5 * s, 1, 2 * c);

    // Legs (bones 1-3 right, 4-6 left). Negative X rotation swings a leg forward (+Z).
    const float right_hip = -25 * s, left_hip = 25 * s;
    const float right_knee = 5 + 50 * std::max(0.0f, c), left_knee = 5 + 50 * std::max(0.0f, -c);
    out.rotation[1] = yxz(0, right_hip, 0);
    out.rotation[2] = yxz(0, right_knee, 0);
    out.rotation[3] = yxz(0, -0.4f * (right_hip + right_knee) * 0.5f, 0);
    out.rotation[4] = yxz(0, left_hip, 0);
    out.rotation[5] = yxz(0, left_knee, 0);
    out.rotation[6] = yxz(0, -0.4f * (left_hip + left_knee) * 0.5f, 0);

    // Spine counter-rotates against the pelvis; the head keeps looking ahead.
    out.rotation[7] = yxz(-3 * s, 2, 0);
    out.rotation[8] = yxz(-2 * s, 1, 0);
    out.rotation[9] = yxz(-1 * s, 1, 0);
    out.rotation[12] = yxz(4 * s, -3 + 2 * s2, 0);

    // Arms hang down (Z rotation from the T-pose) and swing opposite to the leg of their side;
    // elbows bend forward.
    out.rotation[14] = yxz(0, 20 * arm, 72);                      // RightArm
    out.rotation[15] = yxz(25 + 10 * std::max(0.0f, -arm), 0, 0); // RightForeArm
    out.rotation[37] = yxz(0, -20 * arm, -72);                    // LeftArm
    out.rotation[38] = yxz(-25 - 10 * std::max(0.0f, arm), 0, 0); // LeftForeArm

    // Fingers relaxed: a slight curl towards the palm.
    for (int b = 17; b <= 35; ++b) {
        if (table.names[size_t(b)].find("InHand") == std::string_view::npos) {
            out.rotation[size_t(b)] = yxz(0, 0, 12);
        }
    }
    for (int b = 40; b <= 58; ++b) {
        if (table.names[size_t(b)].find("InHand") == std::string_view::npos) {
            out.rotation[size_t(b)] = yxz(0, 0, -12);
        }
    }
}

} // namespace axis
