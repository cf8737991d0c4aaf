// 16 avatars at 240 Hz for 10 s over loopback TCP: no frame may go missing, and the record
// queue must hand every single frame to its consumer, in order.
#include "core/net/receiver.h"
#include "core/sim/sim_server.h"
#include "net/net_test_util.h"

#include <doctest/doctest.h>
#include <vector>

using namespace axis;
using axis::test::wait_until;

TEST_CASE("stress: 16 avatars x 240 Hz x 10 s, zero frames missing, record queue gets every frame") {
    constexpr int kAvatars = 16;
    constexpr uint64_t kBatches = 240 * 10;
    SimServerConfig sc;
    sc.sim.rate_hz = 240;
    sc.sim.avatar_count = kAvatars;
    sc.max_batches = kBatches;
    sc.wait_for_clients = 1;
    SimServer server;
    Receiver rx;
    std::string error;
    REQUIRE_MESSAGE(test::start_tcp_pair(sc, server, rx, error), error);

    std::vector<uint32_t> next_index(kAvatars, 0);
    std::vector<uint64_t> got(kAvatars, 0);
    uint64_t total = 0, out_of_order = 0;
    auto frame = std::make_unique<AnyFrame>();
    FrameInfo info;
    // A recorder that drains at a game-like cadence while the stream runs.
    const bool complete = wait_until(
        [&] {
            while (rx.pop_recorded(*frame, &info)) {
                uint32_t a = frame->avatar_index();
                if (a >= uint32_t(kAvatars)) {
                    ++out_of_order;
                    continue;
                }
                out_of_order += frame->frame_index() != next_index[a];
                next_index[a] = frame->frame_index() + 1;
                ++got[a];
                ++total;
            }
            return total >= kAvatars * kBatches;
        },
        40000);
    CHECK(complete);
    CHECK(total == kAvatars * kBatches);
    CHECK(out_of_order == 0);
    const ReceiverStats st = rx.stats();
    CHECK(st.record_overflows == 0);
    CHECK(st.resyncs == 0);
    CHECK(st.decode_errors == 0);
    std::vector<AvatarInfo> avatars = rx.avatars();
    CHECK(avatars.size() == size_t(kAvatars));
    for (const AvatarInfo& a : avatars) {
        CHECK(a.stats.frames == kBatches);
        CHECK(a.stats.motion.frames_missing == 0);
        CHECK(got[a.avatar_index] == kBatches);
    }
    MESSAGE("frames " << total << ", receive thread CPU " << double(st.thread_cpu_ns) / 1e6 << " ms, fps "
                      << avatars.front().stats.motion.fps << ", jitter "
                      << avatars.front().stats.motion.jitter_ms << " ms");
}
