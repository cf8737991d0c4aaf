#include "one_euro_filter.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

namespace axis {

namespace {

float smoothing(float cutoff_hz, double dt) {
    double tau = 1.0 / (2.0 * glm::pi<double>() * double(cutoff_hz > 1e-6f ? cutoff_hz : 1e-6f));
    return float(1.0 / (1.0 + tau / dt));
}

} // namespace

glm::vec3 OneEuroVec3::filter(const glm::vec3& x, double t, const OneEuroParams& p) {
    if (!primed_) {
        primed_ = true;
        last_time_ = t;
        x_ = x;
        dx_ = glm::vec3(0);
        return x_;
    }
    double dt = t - last_time_;
    if (!(dt > 0)) {
        return x_; // same or older timestamp: nothing new to smooth
    }
    last_time_ = t;
    glm::vec3 dx = (x - x_) / float(dt);
    dx_ += (dx - dx_) * smoothing(p.d_cutoff, dt);
    float cutoff = p.min_cutoff + p.beta * glm::length(dx_);
    x_ += (x - x_) * smoothing(cutoff, dt);
    return x_;
}

glm::quat OneEuroQuat::filter(const glm::quat& q_in, double t, const OneEuroParams& p) {
    if (!primed_) {
        primed_ = true;
        last_time_ = t;
        q_ = q_in;
        speed_ = 0;
        return q_;
    }
    double dt = t - last_time_;
    if (!(dt > 0)) {
        return q_;
    }
    last_time_ = t;
    glm::quat q = glm::dot(q_, q_in) < 0 ? -q_in : q_in;
    float c = glm::clamp(std::fabs(glm::dot(q_, q)), 0.0f, 1.0f);
    float angle = 2.0f * std::acos(c);
    float speed = angle / float(dt);
    speed_ += (speed - speed_) * smoothing(p.d_cutoff, dt);
    float cutoff = p.min_cutoff + p.beta * speed_;
    q_ = glm::normalize(glm::slerp(q_, q, smoothing(cutoff, dt)));
    return q_;
}

void PoseFilter::apply(const SourceSkeleton& skeleton, SourcePose& pose, double t) {
    for (int i = 0; i < kBoneCount; ++i) {
        pose.local_rotation[size_t(i)] =
            rotations_[size_t(i)].filter(pose.local_rotation[size_t(i)], t, rotation);
    }
    pose.local_position[0] = hips_.filter(pose.local_position[0], t, position);
    forward_kinematics(skeleton, pose);
}

void PoseFilter::reset() {
    for (auto& r : rotations_) {
        r.reset();
    }
    hips_.reset();
}

} // namespace axis
