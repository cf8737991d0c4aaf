#include "core/net/record_queue.h"

#include <cstdint>
#include <doctest/doctest.h>
#include <thread>
#include <vector>

using namespace axis;

TEST_CASE(
    "record queue: variable sizes wrap around the ring in order; frames past the record window are refused") {
    RecordQueue q;
    q.reset(4); // about 4 BVH frames plus slack
    std::vector<uint8_t> out;
    FrameInfo info;
    uint64_t pushed = 0, popped = 0, refused = 0;
    // Sizes that do not divide the ring, so records hit the end at every offset.
    for (int round = 0; round < 2000; ++round) {
        size_t size = 1 + size_t(round * 37 % 5000);
        std::vector<uint8_t> frame(size, uint8_t(round));
        FrameInfo fi;
        fi.sequence = uint64_t(round);
        fi.avatar_index = uint32_t(size);
        fi.receive_ns = int64_t(round) * 1000000000; // a frame a second: the window holds about 5
        if (q.push(fi, frame.data(), frame.size())) {
            ++pushed;
        } else {
            ++refused;
            // Drain and retry: after draining there is always room for one frame.
            while (q.pop(info, out)) {
                ++popped;
                CHECK(out.size() == info.avatar_index);
                CHECK(out.front() == uint8_t(info.sequence));
                CHECK(out.back() == uint8_t(info.sequence));
            }
            REQUIRE(q.push(fi, frame.data(), frame.size()));
            ++pushed;
        }
    }
    while (q.pop(info, out)) {
        ++popped;
    }
    CHECK(refused > 0);
    CHECK(pushed == 2000);
    CHECK(popped == pushed);
    CHECK(q.frames() == 0);
}

TEST_CASE("record queue: concurrent producer and consumer keep every frame in order") {
    RecordQueue q;
    q.reset(16);
    constexpr uint64_t kCount = 20000;
    std::thread producer([&] {
        std::vector<uint8_t> frame(1480);
        for (uint64_t i = 0; i < kCount;) {
            FrameInfo fi;
            fi.sequence = i;
            frame.resize(700 + (i % 900));
            frame[0] = uint8_t(i);
            if (q.push(fi, frame.data(), frame.size())) {
                ++i;
            }
        }
    });
    std::vector<uint8_t> out;
    FrameInfo info;
    uint64_t next = 0, wrong = 0;
    while (next < kCount) {
        if (q.pop(info, out)) {
            wrong += info.sequence != next || out.size() != 700 + (next % 900) || out[0] != uint8_t(next);
            ++next;
        }
    }
    producer.join();
    CHECK(wrong == 0);
}
