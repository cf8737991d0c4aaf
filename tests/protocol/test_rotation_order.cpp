// Euler channel triples to quaternions for the six orders, and back.
#include "core/protocol/rotation_order.h"
#include "protocol/protocol_fixtures.h"

#include <cmath>
#include <doctest/doctest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/quaternion.hpp>

using namespace axis;

namespace {

// Independent reference: rotation matrices multiplied in channel order.
glm::mat4 axis_matrix(char axis, float degrees) {
    glm::vec3 a(axis == 'X', axis == 'Y', axis == 'Z');
    return glm::rotate(glm::mat4(1), glm::radians(degrees), a);
}

float quat_distance(const glm::quat& a, const glm::quat& b) {
    return 1.0f - std::abs(glm::dot(a, b));
}

const RotationOrder kOrders[] = {RotationOrder::XYZ, RotationOrder::XZY, RotationOrder::YXZ,
                                 RotationOrder::YZX, RotationOrder::ZXY, RotationOrder::ZYX};

} // namespace

TEST_CASE("euler_to_quat is R = R(ch0) * R(ch1) * R(ch2) for every order") {
    axis::test::Rng rng(5);
    for (RotationOrder order : kOrders) {
        std::string_view name = to_string(order);
        CAPTURE(name);
        for (int i = 0; i < 50; ++i) {
            glm::vec3 e(rng.uniform(-180, 180), rng.uniform(-180, 180), rng.uniform(-180, 180));
            glm::mat4 m = axis_matrix(name[0], e.x) * axis_matrix(name[1], e.y) * axis_matrix(name[2], e.z);
            glm::quat expect = glm::quat_cast(m);
            glm::quat q = euler_to_quat(e, order);
            CHECK(quat_distance(q, expect) < 1e-5f);
            CHECK(glm::length(q) == doctest::Approx(1.0f).epsilon(1e-5));
        }
    }
}

TEST_CASE("YXZ (the default): a pure Y turn, and channel order matters") {
    CHECK(kDefaultRotationOrder == RotationOrder::YXZ);
    glm::quat y90 = euler_to_quat({90, 0, 0}, RotationOrder::YXZ);
    glm::vec3 v = y90 * glm::vec3(0, 0, 1);
    CHECK(v.x == doctest::Approx(1.0f));
    CHECK(v.z == doctest::Approx(0.0f).epsilon(1e-6));
    // Ry(90) * Rx(90) applied to +Z: Rx turns +Z to -Y, Ry leaves -Y alone.
    glm::vec3 w = euler_to_quat({90, 90, 0}, RotationOrder::YXZ) * glm::vec3(0, 0, 1);
    CHECK(w.y == doctest::Approx(-1.0f));
    glm::vec3 u = euler_to_quat({90, 90, 0}, RotationOrder::XYZ) * glm::vec3(0, 0, 1);
    CHECK(u.y != doctest::Approx(-1.0f));
}

TEST_CASE("quat_to_euler inverts euler_to_quat, including at gimbal lock") {
    axis::test::Rng rng(9);
    for (RotationOrder order : kOrders) {
        CAPTURE(to_string(order));
        for (int i = 0; i < 100; ++i) {
            glm::vec3 e(rng.uniform(-180, 180), rng.uniform(-89, 89), rng.uniform(-180, 180));
            glm::quat q = euler_to_quat(e, order);
            glm::vec3 back = quat_to_euler(q, order);
            CHECK(quat_distance(euler_to_quat(back, order), q) < 1e-5f);
            CHECK(back.y == doctest::Approx(e.y).epsilon(1e-3));
        }
        for (float middle : {90.0f, -90.0f}) {
            glm::vec3 e(37, middle, -20);
            glm::quat q = euler_to_quat(e, order);
            glm::vec3 back = quat_to_euler(q, order);
            CHECK(quat_distance(euler_to_quat(back, order), q) < 1e-5f);
        }
    }
}

TEST_CASE("rotation order names parse both ways") {
    for (RotationOrder order : kOrders) {
        auto parsed = parse_rotation_order(to_string(order));
        REQUIRE(parsed.has_value());
        CHECK(*parsed == order);
    }
    CHECK(parse_rotation_order("yxz") == RotationOrder::YXZ);
    CHECK_FALSE(parse_rotation_order("XXZ").has_value());
    CHECK_FALSE(parse_rotation_order("").has_value());
}
