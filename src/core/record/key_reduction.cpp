#include "key_reduction.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

namespace axis {

float rotation_angle_degrees(const glm::quat& a, const glm::quat& b) {
    // In double and through atan2: acos of a dot product near 1 cannot resolve 0.1 degree in float.
    glm::dquat r = glm::inverse(glm::dquat(a)) * glm::dquat(b);
    double v = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
    return float(glm::degrees(2.0 * std::atan2(v, std::fabs(r.w))));
}

namespace {

template <class Key> size_t locate(const std::vector<Key>& keys, float time) {
    auto it =
        std::upper_bound(keys.begin(), keys.end(), time, [](float t, const Key& k) { return t < k.time; });
    size_t i = size_t(it - keys.begin());
    return i == 0 ? 0 : i - 1;
}

glm::quat interp(const RotationKey& a, const RotationKey& b, float t) {
    float span = b.time - a.time;
    float w = span > 0 ? (t - a.time) / span : 0;
    return glm::slerp(a.value, b.value, w);
}

glm::vec3 interp(const PositionKey& a, const PositionKey& b, float t) {
    float span = b.time - a.time;
    float w = span > 0 ? (t - a.time) / span : 0;
    return a.value + (b.value - a.value) * w;
}

// Whether keys i..j can be replaced by the segment i -> j.
template <class Key> bool segment_ok(const std::vector<Key>& k, size_t i, size_t j, float bound) {
    for (size_t m = i + 1; m < j; ++m) {
        if (interpolation_error(k[i], k[j], k[m]) > bound) {
            return false;
        }
    }
    return true;
}

// Greedy: from each kept key, the longest verified segment, found by galloping then bisection, so a
// long still track costs O(n log n) instead of O(n^2). Every accepted segment is checked at every key
// it drops, so the bound holds whatever the search skips.
template <class Key> void reduce(std::vector<Key>& keys, float bound) {
    if (keys.size() <= 2 || !(bound > 0)) {
        return;
    }
    std::vector<Key> out;
    out.push_back(keys[0]);
    const size_t n = keys.size();
    size_t i = 0;
    while (i + 1 < n) {
        size_t good = i + 1;
        size_t step = 1;
        size_t bad = n; // first length known to fail (exclusive bound)
        while (true) {
            size_t cand = i + 1 + step;
            if (cand >= n) {
                cand = n - 1;
            }
            if (cand <= good) {
                break;
            }
            if (segment_ok(keys, i, cand, bound)) {
                good = cand;
                if (cand == n - 1) {
                    break;
                }
                step *= 2;
            } else {
                bad = cand;
                break;
            }
        }
        while (bad != n && bad - good > 1) {
            size_t mid = good + (bad - good) / 2;
            if (segment_ok(keys, i, mid, bound)) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        out.push_back(keys[good]);
        i = good;
    }
    keys.swap(out);
}

} // namespace

float interpolation_error(const RotationKey& a, const RotationKey& b, const RotationKey& m) {
    return rotation_angle_degrees(interp(a, b, m.time), m.value);
}

float interpolation_error(const PositionKey& a, const PositionKey& b, const PositionKey& m) {
    return glm::length(interp(a, b, m.time) - m.value);
}

void reduce_keys(std::vector<RotationKey>& keys, float max_error_degrees) {
    // Consecutive keys on the same hemisphere, so that interpolation never takes the long way round.
    for (size_t i = 1; i < keys.size(); ++i) {
        if (glm::dot(keys[i - 1].value, keys[i].value) < 0) {
            keys[i].value = -keys[i].value;
        }
    }
    reduce(keys, max_error_degrees);
}

void reduce_keys(std::vector<PositionKey>& keys, float max_error_metres) {
    reduce(keys, max_error_metres);
}

void reduce_keys(Take& take, const KeyReductionBounds& bounds) {
    for (BoneTrack& t : take.tracks) {
        reduce_keys(t.rotation, bounds.rotation_degrees);
        reduce_keys(t.position, bounds.position_metres);
    }
}

glm::quat sample_track(const std::vector<RotationKey>& keys, float time) {
    size_t i = locate(keys, time);
    if (i + 1 >= keys.size() || time <= keys[i].time) {
        return keys[i].value;
    }
    return interp(keys[i], keys[i + 1], time);
}

glm::vec3 sample_track(const std::vector<PositionKey>& keys, float time) {
    size_t i = locate(keys, time);
    if (i + 1 >= keys.size() || time <= keys[i].time) {
        return keys[i].value;
    }
    return interp(keys[i], keys[i + 1], time);
}

} // namespace axis
