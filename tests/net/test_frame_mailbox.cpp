#include "core/base/frame_mailbox.h"
#include "core/base/spsc_ring.h"
#include "core/net/record_queue.h"

#include <atomic>
#include <doctest/doctest.h>
#include <thread>
#include <vector>

using namespace axis;

namespace {
// Every member carries the same counter: a torn read shows up as members that disagree.
struct Big {
    uint64_t v[256];
};
} // namespace

TEST_CASE("mailbox: empty, then always the newest published value") {
    FrameMailbox<int> box;
    CHECK(box.read() == nullptr);
    box.write_buffer() = 1;
    box.publish();
    REQUIRE(box.read() != nullptr);
    CHECK(*box.read() == 1);
    box.write_buffer() = 2;
    box.publish();
    box.write_buffer() = 3;
    box.publish();
    CHECK(*box.read() == 3);
    CHECK(*box.read() == 3); // nothing new: the same value again
}

TEST_CASE("mailbox: a reader on another thread never sees a torn value and never goes back") {
    auto box = std::make_unique<FrameMailbox<Big>>();
    std::atomic<bool> done{false};
    constexpr uint64_t kWrites = 20000;
    std::thread writer([&] {
        for (uint64_t n = 1; n <= kWrites; ++n) {
            Big& b = box->write_buffer();
            for (auto& x : b.v) {
                x = n;
            }
            box->publish();
        }
        done.store(true);
    });
    uint64_t last = 0, torn = 0, backwards = 0, reads = 0;
    while (!done.load() || reads == 0) {
        if (const Big* b = box->read()) {
            ++reads;
            for (auto x : b->v) {
                torn += x != b->v[0];
            }
            backwards += b->v[0] < last;
            last = b->v[0];
        }
    }
    writer.join();
    CHECK(torn == 0);
    CHECK(backwards == 0);
    REQUIRE(box->read() != nullptr);
    CHECK(box->read()->v[0] == kWrites);
}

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
