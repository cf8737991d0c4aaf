#include "interpolation_buffer.h"

#include <glm/gtc/quaternion.hpp>

namespace axis {

void InterpolationBuffer::push(double t, const SourcePose& pose) {
    if (count_ > 0) {
        const Entry& newest = entries_[size_t((head_ + count_ - 1) % kCapacity)];
        if (t < newest.time) {
            clear();
        }
    }
    if (count_ == kCapacity) {
        head_ = (head_ + 1) % kCapacity;
        --count_;
    }
    Entry& e = entries_[size_t((head_ + count_) % kCapacity)];
    e.time = t;
    e.pose = pose;
    ++count_;
}

bool InterpolationBuffer::sample(const SourceSkeleton& skeleton, double render_time, SourcePose& out) const {
    if (count_ == 0) {
        return false;
    }
    const double t = render_time - delay_;
    auto at = [&](int k) -> const Entry& { return entries_[size_t((head_ + k) % kCapacity)]; };
    const Entry& oldest = at(0);
    const Entry& newest = at(count_ - 1);
    if (t <= oldest.time || count_ == 1) {
        out = t <= oldest.time ? oldest.pose : newest.pose;
        return true;
    }
    if (t >= newest.time) {
        out = newest.pose;
        return true;
    }
    int k = count_ - 2;
    while (k > 0 && at(k).time > t) {
        --k;
    }
    const Entry& a = at(k);
    const Entry& b = at(k + 1);
    const double span = b.time - a.time;
    const float w = span > 0 ? float((t - a.time) / span) : 1.0f;
    for (int i = 0; i < kBoneCount; ++i) {
        glm::quat qa = a.pose.local_rotation[size_t(i)];
        glm::quat qb = b.pose.local_rotation[size_t(i)];
        if (glm::dot(qa, qb) < 0) {
            qb = -qb;
        }
        out.local_rotation[size_t(i)] = glm::normalize(glm::slerp(qa, qb, w));
        out.local_position[size_t(i)] =
            a.pose.local_position[size_t(i)] +
            (b.pose.local_position[size_t(i)] - a.pose.local_position[size_t(i)]) * w;
    }
    forward_kinematics(skeleton, out);
    return true;
}

} // namespace axis
