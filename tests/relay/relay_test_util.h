// Helpers of the relay tests: the frames a simulator sends, decoded, and the angle between two
// rotations.
#pragma once

#include "core/protocol/decoder.h"
#include "core/protocol/framer.h"
#include "core/sim/simulator.h"

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

namespace axis::test {

// Up to `limit` BVH frames of a simulator with that configuration (empty when it cannot open).
inline std::vector<BvhFrame> simulated_frames(const SimulatorConfig& config, size_t limit) {
    std::vector<BvhFrame> out;
    Simulator sim;
    if (!sim.open(config)) {
        return out;
    }
    SimBatch batch;
    Framer framer(false);
    RawFrame raw;
    AnyFrame any;
    while (out.size() < limit && sim.next(batch)) {
        framer.feed(batch.bytes.data(), batch.bytes.size());
        while (framer.next(raw)) {
            if (decode(raw, any) && (any.kind == FrameKind::Bvh || any.kind == FrameKind::BvhString)) {
                out.push_back(any.bvh);
            }
        }
    }
    return out;
}

// The angle of the rotation from a to b, in degrees (q and -q are the same rotation).
inline double angle_deg(const glm::quat& a, const glm::quat& b) {
    const glm::dquat da(a.w, a.x, a.y, a.z), db(b.w, b.x, b.y, b.z);
    const double d = std::fabs(glm::dot(glm::normalize(da), glm::normalize(db)));
    return 2.0 * std::acos(std::min(1.0, d)) * 180.0 / 3.14159265358979323846;
}

} // namespace axis::test
