#include "core/base/frame_mailbox.h"

#include <atomic>
#include <cstdint>
#include <doctest/doctest.h>
#include <memory>
#include <thread>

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
