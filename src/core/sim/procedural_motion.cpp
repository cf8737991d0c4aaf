#include "procedural_motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/constants.hpp>

namespace axis {

namespace {

constexpr double kStepPeriod = 1.1;   // seconds per full gait cycle (two steps)
constexpr double kCircleRadius = 200; // cm
constexpr double kSpeed = 110;        // cm/s along the circle

// Where each foot meets the floor, in the foot's frame (cm): the toe is the PNS template's
// foot End Site (14 cm forward, at the sole), the heel sits under the ankle a little behind.
// The sole's depth below the ankle is the ankle's rest height, so the rest pose stands on y = 0.
constexpr float kToeForward = 14.0f;
constexpr float kHeelBack = 4.0f;
// Width of the soft minimum that picks the supporting point (cm): the lowest contact point stays
// within kFloorBlend * ln(4) of the floor, and the hips' height changes smoothly as support
// passes from heel to toe to the other foot (a hard minimum would kink the Calc accelerations).
constexpr float kFloorBlend = 1.5f;

// 0 at x = -1, 1 at x = 1, flat at -1: a smooth stand-in for max(0, x) in the gait curves, so
// velocities and accelerations stay continuous.
float ease(float x) {
    const float u = 0.5f * (1.0f + x);
    return u * u;
}

float ankle_rest_height() {
    const BoneTable& table = bone_table(SkeletonKind::AxisStudio);
    return table.rest_offsets[0].y + table.rest_offsets[1].y + table.rest_offsets[2].y +
           table.rest_offsets[3].y;
}

glm::vec3 foot_point(const glm::quat& foot_rotation, const glm::vec3& foot_position, float forward) {
    const float ankle_height = ankle_rest_height();
    return foot_position + foot_rotation * glm::vec3(0, -ankle_height, forward);
}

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
    // Height is set at the end, from the feet.
    out.offset[0] = glm::vec3(float(kCircleRadius * (1 - std::cos(heading)) + 300.0 * avatar), 0.0f,
                              float(kCircleRadius * std::sin(heading)));
    out.rotation[0] = yxz(float(glm::degrees(heading)) + 5 * s, 1, 2 * c);

    // Legs (bones 1-3 right, 4-6 left). Negative X rotation swings a leg forward (+Z).
    const float right_hip = -25 * s, left_hip = 25 * s;
    const float right_knee = 5 + 50 * ease(c), left_knee = 5 + 50 * ease(-c);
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
    out.rotation[14] = yxz(0, 20 * arm, 72);            // RightArm
    out.rotation[15] = yxz(25 + 10 * ease(-arm), 0, 0); // RightForeArm
    out.rotation[37] = yxz(0, -20 * arm, -72);          // LeftArm
    out.rotation[38] = yxz(-25 - 10 * ease(arm), 0, 0); // LeftForeArm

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

    // Stand on the floor: lift the hips so that the lowest heel or toe touches y = 0.
    std::array<glm::quat, kBoneCount> rot;
    std::array<glm::vec3, kBoneCount> pos;
    out.global(table, rot, pos);
    float contacts[4];
    float lowest = 1e9f;
    for (int side = 0; side < 2; ++side) {
        const size_t foot = size_t(side == 0 ? 3 : 6);
        contacts[2 * side] = toe_point(rot[foot], pos[foot]).y;
        contacts[2 * side + 1] = heel_point(rot[foot], pos[foot]).y;
        lowest = std::min({lowest, contacts[2 * side], contacts[2 * side + 1]});
    }
    float sum = 0;
    for (float y : contacts) {
        sum += std::exp(-(y - lowest) / kFloorBlend);
    }
    out.offset[0].y = -(lowest - kFloorBlend * std::log(sum)); // minus the soft minimum
}

glm::vec3 toe_point(const glm::quat& foot_rotation, const glm::vec3& foot_position) {
    return foot_point(foot_rotation, foot_position, kToeForward);
}

glm::vec3 heel_point(const glm::quat& foot_rotation, const glm::vec3& foot_position) {
    return foot_point(foot_rotation, foot_position, -kHeelBack);
}

} // namespace axis
