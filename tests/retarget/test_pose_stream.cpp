// PoseStream: what the modifier shows each render frame, from the newest received frame.
#include "core/retarget/pose_stream.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>

using namespace axis;

namespace {

SourcePose pose_with_hips_x(const SourceSkeleton& s, float x) {
    SourcePose p = SourcePose::rest(s);
    p.local_position[0].x = x;
    forward_kinematics(s, p);
    return p;
}

} // namespace

TEST_CASE(
    "pose stream: without filter or delay it shows the newest frame, and a repeated sequence is ignored") {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    PoseStream stream;
    stream.configure(OneEuroParams{}, false, 0.0);
    CHECK_FALSE(stream.has_frame());
    CHECK(stream.offer(s, 7, 1.0, pose_with_hips_x(s, 0.25f)));
    double shown = 0;
    CHECK(stream.sample(s, 5.0, shown).global_position[0].x == doctest::Approx(0.25f));
    CHECK(shown == doctest::Approx(1.0));
    // The same frame offered again (a render faster than the stream) changes nothing.
    CHECK_FALSE(stream.offer(s, 7, 2.0, pose_with_hips_x(s, 0.75f)));
    CHECK(stream.sample(s, 5.0, shown).global_position[0].x == doctest::Approx(0.25f));
    CHECK(shown == doctest::Approx(1.0));
    CHECK(stream.offer(s, 8, 2.0, pose_with_hips_x(s, 0.75f)));
    CHECK(stream.sample(s, 5.0, shown).global_position[0].x == doctest::Approx(0.75f));
}

TEST_CASE("pose stream: the filter runs once per new frame, not once per render") {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    OneEuroParams p;
    p.min_cutoff = 1.0f;
    PoseStream stream;
    stream.configure(p, true, 0.0);
    double shown = 0;
    stream.offer(s, 1, 0.0, pose_with_hips_x(s, 0.0f));
    stream.offer(s, 2, 1.0 / 60, pose_with_hips_x(s, 1.0f));
    const float once = stream.sample(s, 0.0, shown).global_position[0].x;
    CHECK(once > 0.0f); // it follows...
    CHECK(once < 0.5f); // ...with the lag of a 1 Hz cutoff
    for (int i = 0; i < 10; ++i) {
        stream.offer(s, 2, 1.0 / 60 + 0.001 * i, pose_with_hips_x(s, 1.0f));
    }
    CHECK(stream.sample(s, 0.0, shown).global_position[0].x == doctest::Approx(once));
    // configure() forgets the history: the next frame passes unfiltered.
    stream.configure(p, true, 0.0);
    stream.offer(s, 3, 2.0, pose_with_hips_x(s, 1.0f));
    CHECK(stream.sample(s, 0.0, shown).global_position[0].x == doctest::Approx(1.0f));
}

TEST_CASE("pose stream: with a delay it interpolates at render time minus the delay, without allocating") {
    const SourceSkeleton s = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    PoseStream stream;
    stream.configure(OneEuroParams{}, false, 0.1);
    const SourcePose a = pose_with_hips_x(s, 0.0f), b = pose_with_hips_x(s, 1.0f);
    double shown = 0;
    stream.offer(s, 1, 1.0, a);
    stream.offer(s, 2, 1.1, b);
    test::AllocationScope counter;
    const float x = stream.sample(s, 1.15, shown).global_position[0].x;
    stream.offer(s, 3, 1.2, a);
    CHECK(counter.count() == 0);
    CHECK(x == doctest::Approx(0.5f).epsilon(1e-4));
    CHECK(shown == doctest::Approx(1.05));
    CHECK(stream.delay() == doctest::Approx(0.1));
}
