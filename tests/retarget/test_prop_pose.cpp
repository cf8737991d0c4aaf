// PropPose (retarget/prop_pose.h): the rigid bodies of a generation C frame in Godot's space, as
// PerformerFrame carries them to the prop nodes; pose_frame() fills them with the pose.
#include "core/live/posed_frame.h"
#include "core/retarget/prop_pose.h"

#include <doctest/doctest.h>
#include <memory>

using namespace axis;

namespace {

RigidBody body(int32_t id, glm::vec3 position_cm, glm::quat rotation) {
    RigidBody b;
    b.id = id;
    b.position = position_cm;
    b.rotation = rotation;
    return b;
}

} // namespace

TEST_CASE("prop pose: centimetres to metres, the wire's rotation normalised, a zero one the identity") {
    const PropPose p = prop_pose(body(7, {10, 250, -40}, glm::quat(2, 0, 2, 0)));
    CHECK(p.id == 7);
    CHECK(p.position.x == doctest::Approx(0.1f));
    CHECK(p.position.y == doctest::Approx(2.5f));
    CHECK(p.position.z == doctest::Approx(-0.4f));
    CHECK(glm::length(p.rotation) == doctest::Approx(1.0f));
    CHECK(p.rotation.w == doctest::Approx(0.70710678f));
    CHECK(p.rotation.y == doctest::Approx(0.70710678f));
    const PropPose zero = prop_pose(body(8, {}, glm::quat(0, 0, 0, 0)));
    CHECK(zero.rotation == glm::quat(1, 0, 0, 0));
}

TEST_CASE("prop poses: pose_frame carries the frame's bodies by id, and a frame without any clears them") {
    auto frame = std::make_unique<BvhFrame>();
    frame->generation = HeaderGeneration::C;
    frame->gen_c.rigid_total = frame->gen_c.rigid_count = 2;
    frame->gen_c.rigid[0] = body(3, {100, 0, 0}, glm::quat(1, 0, 0, 0));
    frame->gen_c.rigid[1] = body(-5, {0, 0, 50}, glm::quat(0, 0, 0, 3));
    FrameInfo info;
    info.sequence = 1;
    auto out = std::make_unique<PerformerFrame>();
    const SourceSkeleton skeleton = SourceSkeleton::standard(SkeletonKind::AxisStudio);
    pose_frame(skeleton, *frame, info, *out);
    REQUIRE(out->props.count == 2);
    const PropPose* three = out->props.find(3);
    REQUIRE(three != nullptr);
    CHECK(three->position.x == doctest::Approx(1.0f));
    const PropPose* minus_five = out->props.find(-5);
    REQUIRE(minus_five != nullptr);
    CHECK(minus_five->position.z == doctest::Approx(0.5f));
    CHECK(minus_five->rotation.z == doctest::Approx(1.0f));
    CHECK(out->props.find(4) == nullptr);

    // The consumers reuse one PerformerFrame: a generation B frame must not leave the last bodies.
    frame->generation = HeaderGeneration::B;
    frame->gen_c.clear();
    info.sequence = 2;
    pose_frame(skeleton, *frame, info, *out);
    CHECK(out->props.count == 0);
    CHECK(out->props.find(3) == nullptr);
}
