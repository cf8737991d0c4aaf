#include "core/base/spsc_ring.h"

#include <cstdint>
#include <doctest/doctest.h>
#include <thread>

using namespace axis;

TEST_CASE("spsc ring: order, full, empty") {
    SpscRing<int> ring(4);
    CHECK(ring.capacity() == 4);
    for (int i = 0; i < 4; ++i) {
        CHECK(ring.push(i));
    }
    CHECK_FALSE(ring.push(99));
    int v = -1;
    for (int i = 0; i < 4; ++i) {
        REQUIRE(ring.pop(v));
        CHECK(v == i);
    }
    CHECK_FALSE(ring.pop(v));
}

TEST_CASE("spsc ring: producer and consumer threads, nothing lost or reordered") {
    SpscRing<uint32_t> ring(64);
    constexpr uint32_t kCount = 200000;
    std::thread producer([&] {
        for (uint32_t i = 0; i < kCount;) {
            if (ring.push(i)) {
                ++i;
            }
        }
    });
    uint32_t expected = 0, wrong = 0, v = 0;
    while (expected < kCount) {
        if (ring.pop(v)) {
            wrong += v != expected;
            ++expected;
        }
    }
    producer.join();
    CHECK(wrong == 0);
}
