// Key reduction: the rebuilt (slerp / lerp) curve stays within the bound at every original key, and
// between keys.
#include "core/record/key_reduction.h"
#include "retarget/retarget_test_util.h"

#include <doctest/doctest.h>

using namespace axis;

namespace {

std::vector<RotationKey> motion_track(std::mt19937& rng, int n, double rate, float noise_deg) {
    std::normal_distribution<float> noise(0, glm::radians(noise_deg));
    std::vector<RotationKey> k;
    for (int i = 0; i < n; ++i) {
        float t = float(i / rate);
        glm::quat q = glm::angleAxis(0.8f * std::sin(1.3f * t), glm::vec3(0, 1, 0)) *
                      glm::angleAxis(0.5f * std::sin(0.7f * t + 1), glm::vec3(1, 0, 0)) *
                      glm::angleAxis(noise(rng), glm::vec3(0, 0, 1));
        if (i % 7 == 3) {
            q = -q; // sign flips of the stream must not matter
        }
        k.push_back({t, q});
    }
    // A held pose in the middle.
    for (int i = n / 2; i < n / 2 + n / 5; ++i) {
        k[size_t(i)].value = k[size_t(n / 2)].value;
    }
    return k;
}

} // namespace

TEST_CASE("key reduction: rotations within 0.1 degree at every original key and in between") {
    std::mt19937 rng(21);
    for (float noise : {0.0f, 0.02f, 0.2f}) {
        std::vector<RotationKey> orig = motion_track(rng, 1200, 60, noise);
        std::vector<RotationKey> red = orig;
        reduce_keys(red, 0.1f);
        float worst = 0, worst_between = 0;
        for (size_t i = 0; i < orig.size(); ++i) {
            worst = std::max(worst, rotation_angle_degrees(sample_track(red, orig[i].time), orig[i].value));
            if (i + 1 < orig.size()) {
                float mid = 0.5f * (orig[i].time + orig[i + 1].time);
                glm::quat a = orig[i].value, b = orig[i + 1].value;
                if (glm::dot(a, b) < 0) {
                    b = -b;
                }
                glm::quat truth = glm::slerp(a, b, 0.5f); // the unreduced curve as Godot plays it
                worst_between =
                    std::max(worst_between, rotation_angle_degrees(sample_track(red, mid), truth));
            }
        }
        MESSAGE("rotation noise " << noise << " deg: " << orig.size() << " -> " << red.size()
                                  << " keys, max error at keys " << worst << " deg, between keys "
                                  << worst_between);
        CHECK(worst <= 0.1f + 1e-4f);
        CHECK(worst_between <= 0.1f + 2e-3f);
        CHECK(red.front().time == orig.front().time);
        CHECK(red.back().time == orig.back().time);
        if (noise == 0.0f) {
            CHECK(red.size() < orig.size() / 4);
        }
    }
}

TEST_CASE("key reduction: positions within 0.5 mm; still tracks collapse to two keys; zero bound keeps all") {
    std::mt19937 rng(22);
    std::normal_distribution<float> noise(0, 0.0001f);
    std::vector<PositionKey> orig;
    for (int i = 0; i < 2000; ++i) {
        float t = i / 90.0f;
        orig.push_back(
            {t, glm::vec3(0.5f * std::sin(t), 0.9f + 0.05f * std::sin(3 * t) + noise(rng), 0.1f * t)});
    }
    std::vector<PositionKey> red = orig;
    reduce_keys(red, 0.0005f);
    float worst = 0;
    for (const PositionKey& k : orig) {
        worst = std::max(worst, glm::length(sample_track(red, k.time) - k.value));
    }
    MESSAGE("positions: " << orig.size() << " -> " << red.size() << " keys, max error " << worst * 1000
                          << " mm");
    CHECK(worst <= 0.0005f + 1e-7f);
    CHECK(red.size() < orig.size() / 2);

    std::vector<PositionKey> still(500, PositionKey{0, glm::vec3(1, 2, 3)});
    for (size_t i = 0; i < still.size(); ++i) {
        still[i].time = float(i) / 60;
    }
    reduce_keys(still, 0.0005f);
    CHECK(still.size() == 2);
    std::vector<PositionKey> all = orig;
    reduce_keys(all, 0);
    CHECK(all.size() == orig.size());
}
