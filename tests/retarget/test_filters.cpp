// One-Euro filter (lag and jitter on synthetic noisy signals, quaternion sign safety) and the
// interpolation buffer.
#include "core/retarget/interpolation_buffer.h"
#include "core/retarget/one_euro_filter.h"
#include "retarget/retarget_test_util.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>
#include <memory>
#include <vector>

using namespace axis;
using namespace axis::test;

namespace {

double rms(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) {
        s += x * x;
    }
    return std::sqrt(s / double(v.size()));
}

} // namespace

TEST_CASE("one-euro: removes jitter from a slow noisy signal") {
    const double rate = 120, dt = 1 / rate;
    std::mt19937 rng(4);
    std::normal_distribution<float> noise(0, 0.005f);
    OneEuroVec3 f;
    OneEuroParams p;
    p.min_cutoff = 1.0f;
    p.beta = 0.5f;
    std::vector<double> raw_err, filt_err, raw_jit, filt_jit;
    glm::vec3 prev_raw{0}, prev_f{0}, prev2_raw{0}, prev2_f{0};
    for (int i = 0; i < int(10 * rate); ++i) {
        double t = i * dt;
        float truth = 0.05f * float(std::sin(2 * glm::pi<double>() * 0.5 * t));
        glm::vec3 x(truth + noise(rng), 1.0f + noise(rng), noise(rng));
        glm::vec3 y = f.filter(x, t, p);
        if (i > int(rate)) {        // after a second of warm-up
            raw_err.push_back(x.z); // the still axes: no lag there, only noise
            filt_err.push_back(y.z);
            raw_jit.push_back(x.x - 2 * prev_raw.x + prev2_raw.x);
            filt_jit.push_back(y.x - 2 * prev_f.x + prev2_f.x);
        }
        prev2_raw = prev_raw;
        prev_raw = x;
        prev2_f = prev_f;
        prev_f = y;
    }
    double jr = rms(raw_jit), jf = rms(filt_jit), er = rms(raw_err), ef = rms(filt_err);
    MESSAGE("one-euro jitter (rms 2nd difference) raw "
            << jr << " filtered " << jf << "; rms noise on a still axis raw " << er << " filtered " << ef);
    CHECK(jf < jr / 10);
    CHECK(ef < er / 4);
}

TEST_CASE("one-euro: lag on a ramp matches the first-order low-pass, and beta cuts it") {
    const double dt = 1.0 / 120;
    auto steady_lag = [&](float beta) {
        OneEuroVec3 f;
        OneEuroParams p;
        p.min_cutoff = 1.0f;
        p.beta = beta;
        p.d_cutoff = 1.0f;
        double lag = 0;
        for (int i = 0; i < 2400; ++i) { // 20 s at 1 m/s
            double t = i * dt;
            glm::vec3 y = f.filter(glm::vec3(float(t), 0, 0), t, p);
            lag = t - double(y.x);
        }
        return lag;
    };
    // Hand-computed: alpha = 1 / (1 + tau / dt), tau = 1 / (2 pi fc); steady ramp lag = v dt (1 - alpha) /
    // alpha.
    const double tau = 1 / (2 * glm::pi<double>() * 1.0);
    const double alpha = 1 / (1 + tau / dt);
    const double expected = dt * (1 - alpha) / alpha;
    double l0 = steady_lag(0), l10 = steady_lag(10);
    MESSAGE("one-euro lag at 1 m/s: beta 0 " << l0 << " s (expected " << expected << "), beta 10 " << l10
                                             << " s");
    CHECK(l0 == doctest::Approx(expected).epsilon(0.01));
    // With beta the cutoff follows the speed: fc = 1 + 10 * 1 = 11 Hz.
    const double tau11 = 1 / (2 * glm::pi<double>() * 11.0);
    const double a11 = 1 / (1 + tau11 / dt);
    CHECK(l10 == doctest::Approx(dt * (1 - a11) / a11).epsilon(0.02));
    CHECK(l10 < l0 / 5);
}

TEST_CASE("one-euro: quaternions are filtered on the short arc, whatever the input sign") {
    const double dt = 1.0 / 60;
    std::mt19937 rng(8);
    std::normal_distribution<float> noise(0, glm::radians(0.5f));
    std::bernoulli_distribution flip(0.5);
    OneEuroQuat f;
    OneEuroParams p;
    p.min_cutoff = 2.0f;
    p.beta = 0.3f;
    std::vector<double> raw_err, filt_err;
    float max_step = 0;
    glm::quat prev(1, 0, 0, 0);
    for (int i = 0; i < 600; ++i) {
        double t = i * dt;
        glm::quat truth = glm::angleAxis(float(0.5 * t), glm::vec3(0, 1, 0)); // 0.5 rad/s turn
        glm::quat n =
            glm::angleAxis(noise(rng), glm::vec3(1, 0, 0)) * glm::angleAxis(noise(rng), glm::vec3(0, 0, 1));
        glm::quat x = truth * n;
        if (flip(rng)) {
            x = -x; // the same rotation
        }
        glm::quat y = f.filter(x, t, p);
        if (i > 0) {
            max_step = std::max(max_step, angle_deg(prev, y));
        }
        prev = y;
        if (i > 60) {
            // The noise tilts the Y axis; the true turn never does, so the tilt is pure noise (no lag).
            auto tilt = [](const glm::quat& q) {
                glm::vec3 a = q * glm::vec3(0, 1, 0);
                return double(glm::degrees(std::atan2(glm::length(glm::cross(a, glm::vec3(0, 1, 0))), a.y)));
            };
            raw_err.push_back(tilt(x));
            filt_err.push_back(tilt(y));
        }
    }
    MESSAGE("one-euro quaternion: rms tilt noise raw " << rms(raw_err) << " deg, filtered " << rms(filt_err)
                                                       << " deg, largest output step " << max_step << " deg");
    CHECK(rms(filt_err) < rms(raw_err) / 2);
    CHECK(max_step < 1.0f); // the turn is 0.48 deg per frame: no sign flip ever shows
}

TEST_CASE("one-euro: the pose filter smooths local rotations and hips, then redoes FK") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    std::mt19937 rng(12);
    PoseFilter pf;
    pf.rotation.min_cutoff = 0.5f;
    SourcePose a = random_pose(s, rng), b = random_pose(s, rng);
    pf.apply(s, a, 0.0);
    SourcePose fb = b;
    pf.apply(s, fb, 1.0 / 60);
    // The first frame passes through; the second moves only part of the way towards b.
    for (int i = 0; i < kBoneCount; ++i) {
        float full = angle_deg(a.local_rotation[size_t(i)], b.local_rotation[size_t(i)]);
        float moved = angle_deg(a.local_rotation[size_t(i)], fb.local_rotation[size_t(i)]);
        CHECK(moved < 0.2f * full + 1e-3f);
    }
    SourcePose check = fb;
    forward_kinematics(s, check);
    for (int i = 0; i < kBoneCount; ++i) {
        CHECK(glm::length(check.global_position[size_t(i)] - fb.global_position[size_t(i)]) < 1e-6f);
    }
    uint64_t before = allocation_count();
    pf.apply(s, b, 2.0 / 60);
    CHECK(allocation_count() == before);
}

TEST_CASE("interpolation buffer: resamples at render time minus the delay") {
    SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    const int la = find_bone(s.kind, "LeftArm"), lh = find_bone(s.kind, "LeftHand");
    auto pose_at = [&](int k) {
        SourcePose p = SourcePose::rest(s);
        p.local_position[0].x = 0.01f * float(k);
        p.local_rotation[size_t(la)] = glm::angleAxis(glm::radians(10.0f * float(k)), glm::vec3(0, 0, 1));
        forward_kinematics(s, p);
        return p;
    };
    auto buf = std::make_unique<InterpolationBuffer>();
    buf->set_delay(0.025);
    SourcePose out;
    CHECK_FALSE(buf->sample(s, 0, out));
    for (int k = 0; k < 3; ++k) {
        buf->push(k / 60.0, pose_at(k));
    }
    // Halfway between frames 1 and 2 after the delay: 15 mm and 15 degrees.
    REQUIRE(buf->sample(s, 0.025 + 1.5 / 60, out));
    CHECK(out.global_position[0].x == doctest::Approx(0.015f).epsilon(1e-4));
    CHECK(angle_deg(out.local_rotation[size_t(la)], glm::angleAxis(glm::radians(15.0f), glm::vec3(0, 0, 1))) <
          1e-3f);
    SourcePose fk = out;
    forward_kinematics(s, fk);
    CHECK(glm::length(fk.global_position[size_t(lh)] - out.global_position[size_t(lh)]) < 1e-6f);
    // Before the oldest and after the newest: hold, never extrapolate.
    REQUIRE(buf->sample(s, 0.0, out));
    CHECK(out.global_position[0].x == 0.0f);
    REQUIRE(buf->sample(s, 5.0, out));
    CHECK(out.global_position[0].x == doctest::Approx(0.02f));
    uint64_t before = allocation_count();
    buf->sample(s, 0.03, out);
    buf->push(3 / 60.0, pose_at(3));
    CHECK(allocation_count() == before);
    // A stream restart (time going back) starts over.
    buf->push(0.001, pose_at(7));
    CHECK(buf->size() == 1);
    // Overflow keeps the newest kCapacity frames.
    buf->clear();
    for (int k = 0; k < InterpolationBuffer::kCapacity + 8; ++k) {
        buf->push(k / 60.0, pose_at(k));
    }
    CHECK(buf->size() == InterpolationBuffer::kCapacity);
    REQUIRE(buf->sample(s, 0.025, out));
    CHECK(out.global_position[0].x == doctest::Approx(0.08f));
}

TEST_CASE("interpolation buffer: the delay is clamped to 0..kMaxDelaySeconds") {
    InterpolationBuffer buffer;
    buffer.set_delay(-1);
    CHECK(buffer.delay() == 0);
    buffer.set_delay(10);
    CHECK(buffer.delay() == InterpolationBuffer::kMaxDelaySeconds);
    buffer.set_delay(0.025);
    CHECK(buffer.delay() == 0.025);
    // kCapacity frames of a 60 Hz stream span the longest delay.
    CHECK(InterpolationBuffer::kCapacity / 60.0 >= InterpolationBuffer::kMaxDelaySeconds);
}
