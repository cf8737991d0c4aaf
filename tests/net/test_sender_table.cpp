// Per-sender reassembly state: bounded in count and bytes with least-recently-active eviction,
// the same table live (UDP on loopback) and when reading the receiver's capture back, so the two
// give the same frames.
#include "core/io/capture_file.h"
#include "core/net/receiver.h"
#include "core/net/sender_table.h"
#include "core/net/socket.h"
#include "core/protocol/bone_table.h"
#include "core/protocol/encoder.h"
#include "net/net_test_util.h"

#include <cstdio>
#include <doctest/doctest.h>
#include <functional>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <memory>
#include <unistd.h>
#include <vector>

using namespace axis;
using axis::test::wait_until;

namespace {

std::vector<uint8_t> sender_frame(uint32_t sender, uint32_t frame_index) {
    return test::bvh_bytes(sender, frame_index, "sender" + std::to_string(sender),
                           float(sender * 1000 + frame_index));
}

// A UDP receiver that also writes the capture a reader will replay.
ReceiverConfig capturing_udp(const std::string& path, int max_avatars) {
    ReceiverConfig rc = test::udp_loopback_config();
    rc.max_avatars = max_avatars;
    rc.capture_path = path;
    return rc;
}

struct Seen {
    uint32_t avatar;
    uint32_t frame_index;
    float first;
    friend bool operator==(const Seen& a, const Seen& b) {
        return a.avatar == b.avatar && a.frame_index == b.frame_index && a.first == b.first;
    }
};

// What a file reader gets from the receiver's capture, framed through its own SenderTable.
std::vector<Seen> replay(const std::string& path, SenderTable& table,
                         const std::function<void()>& after_chunk = {}) {
    std::vector<Seen> out;
    CaptureReader reader;
    REQUIRE(reader.open(path));
    CaptureChunk chunk;
    auto frame = std::make_unique<AnyFrame>();
    while (reader.next(chunk)) {
        Framer& framer = table.framer_for(chunk.source_ipv4, chunk.source_port);
        framer.feed(chunk.bytes.data(), chunk.bytes.size());
        RawFrame raw;
        while (framer.next(raw)) {
            if (decode(raw, *frame)) {
                out.push_back({frame->avatar_index(), frame->frame_index(), frame->bvh.values[0]});
            }
        }
        if (after_chunk) {
            after_chunk();
        }
    }
    return out;
}

std::string temp_path(const char* name) {
    return "/tmp/axis_sender_table_test_" + std::to_string(::getpid()) + "_" + name;
}

// Every sender sends the first 1024 bytes of its frame, then every sender the rest: each frame
// is reassembled only if its sender's state survived the other senders' datagrams.
void live_round(std::vector<Socket>& socks, const Endpoint& to, uint32_t frame_index) {
    std::vector<std::vector<uint8_t>> frames;
    for (size_t k = 0; k < socks.size(); ++k) {
        frames.push_back(sender_frame(uint32_t(k), frame_index));
        REQUIRE(socks[k].send_to(frames[k].data(), 1024, to) == 1024);
    }
    for (size_t k = 0; k < socks.size(); ++k) {
        const size_t rest = frames[k].size() - 1024;
        REQUIRE(socks[k].send_to(frames[k].data() + 1024, rest, to) == long(rest));
    }
}

} // namespace

TEST_CASE("sender table: least recently active sender is evicted; counts and bytes are bounded") {
    SenderTable t(3);
    Framer& a = t.framer_for(1, 10);
    Framer& b = t.framer_for(2, 10);
    t.framer_for(3, 10);
    CHECK(&t.framer_for(1, 10) == &a); // 1 is now the most recent; 2 the least
    const std::vector<uint8_t> f = sender_frame(0, 1);
    b.feed(f.data(), 100); // 2 holds a partial frame
    RawFrame raw;
    CHECK_FALSE(b.next(raw));
    CHECK(t.buffered() == 100);
    Framer& d = t.framer_for(4, 10); // takes 2's framer
    CHECK(&d == &b);
    CHECK(t.evictions() == 1);
    CHECK(t.evicted_bytes() == 100);
    CHECK(t.stats().bytes_skipped == 100);
    CHECK(t.buffered() == 0);
    CHECK(t.senders() == 3);
    CHECK(t.memory_bytes() == 3 * SenderTable::bytes_per_sender());
    // Same port, other address: another sender.
    t.framer_for(1, 11);
    CHECK(t.evictions() == 2);
    t.clear();
    CHECK(t.senders() == 0);
    CHECK(&t.framer_for(0, 0) != nullptr);
    CHECK(t.memory_bytes() == 3 * SenderTable::bytes_per_sender()); // nothing new allocated
}

TEST_CASE(
    "udp: 40 interleaved senders with split frames all get through live, and the capture replays the same") {
    const std::string path = temp_path("40.axcap");
    Receiver rx;
    REQUIRE(rx.start(capturing_udp(path, 64)));
    const Endpoint to{0x7f000001, rx.bound_port()};
    constexpr int kSenders = 40, kRounds = 10;
    std::vector<Socket> socks(kSenders);
    for (Socket& s : socks) {
        REQUIRE(s.open(Socket::Type::Udp));
    }
    std::vector<Seen> live;
    auto frame = std::make_unique<AnyFrame>();
    for (int round = 0; round < kRounds; ++round) {
        live_round(socks, to, uint32_t(round));
        // One round at a time, so the socket buffer never overflows on a busy machine.
        REQUIRE(wait_until(
            [&] { return live.size() + rx.recorded_pending() >= size_t(kSenders * (round + 1)); }, 5000));
        while (rx.pop_recorded(*frame)) {
            live.push_back({frame->avatar_index(), frame->frame_index(), frame->bvh.values[0]});
        }
    }
    rx.stop();
    CHECK(live.size() == size_t(kSenders * kRounds));
    for (const Seen& s : live) {
        CHECK(s.first == float(s.avatar * 1000 + s.frame_index));
    }
    CHECK(rx.stats().senders_evicted == 0);
    CHECK(rx.stats().resyncs == 0);
    SenderTable table;
    CHECK(replay(path, table) == live);
    std::remove(path.c_str());
}

TEST_CASE("udp: more senders than the table holds: frames are lost and counted, live and replay alike") {
    const std::string path = temp_path("80.axcap");
    Receiver rx;
    REQUIRE(rx.start(capturing_udp(path, 128)));
    const Endpoint to{0x7f000001, rx.bound_port()};
    const int senders = int(SenderTable::kDefaultCapacity) + 16;
    std::vector<Socket> socks(static_cast<size_t>(senders));
    for (Socket& s : socks) {
        REQUIRE(s.open(Socket::Type::Udp));
    }
    live_round(socks, to, 0);
    // Then one sender alone: its frames always get through.
    for (uint32_t i = 1; i <= 5; ++i) {
        auto f = sender_frame(0, i);
        REQUIRE(socks[0].send_to(f.data(), f.size(), to) == long(f.size()));
    }
    REQUIRE(wait_until(
        [&] {
            return rx.stats().bytes ==
                   uint64_t(senders) * sender_frame(0, 0).size() + 5 * sender_frame(0, 1).size();
        },
        5000));
    rx.stop();
    std::vector<Seen> live;
    auto frame = std::make_unique<AnyFrame>();
    while (rx.pop_recorded(*frame)) {
        live.push_back({frame->avatar_index(), frame->frame_index(), frame->bvh.values[0]});
    }
    const ReceiverStats st = rx.stats();
    MESSAGE(senders << " senders: " << live.size() << " frames live, " << st.senders_evicted << " evictions, "
                    << st.bytes_skipped << " bytes skipped");
    CHECK(st.senders_evicted > 0);
    CHECK(st.bytes_skipped > 0);
    CHECK(live.size() >= 5);
    SenderTable table;
    CHECK(replay(path, table) == live);
    CHECK(table.evictions() == st.senders_evicted);
    std::remove(path.c_str());
}

TEST_CASE("capture: 16,000 UDP senders are read back in bounded memory") {
    const std::string path = temp_path("16k.axcap");
    {
        CaptureWriter w;
        REQUIRE(w.open(path, CaptureTransport::Udp));
        const std::vector<uint8_t> f = sender_frame(1, 0);
        for (uint32_t k = 0; k < 16000; ++k) {
            // Half a frame each: every sender leaves reassembly state behind.
            REQUIRE(w.write(int64_t(k) * 1000, 0x0a000000 + k / 60000, uint16_t(1024 + k), f.data(), 600));
        }
        for (uint32_t i = 0; i < 10; ++i) {
            const std::vector<uint8_t> whole = sender_frame(7, i);
            REQUIRE(w.write(int64_t(16000 + i) * 1000, 0x7f000001, 9000, whole.data(), whole.size()));
        }
        REQUIRE(w.close());
    }
    // glibc tells the heap in use; elsewhere (mingw) only the table's own bound is checked.
    auto heap_in_use = []() -> size_t {
#if defined(__GLIBC__)
        return mallinfo2().uordblks;
#else
        return 0;
#endif
    };
    const size_t heap_before = heap_in_use();
    SenderTable table;
    size_t peak = 0;
    const std::vector<Seen> frames = replay(path, table, [&] {
        const size_t heap = heap_in_use();
        peak = heap > peak ? heap : peak;
    });
    const size_t grown = peak > heap_before ? peak - heap_before : 0;
    MESSAGE("16000 senders: table holds " << table.memory_bytes() / 1024 << " KiB (bound "
                                          << table.capacity() * SenderTable::bytes_per_sender() / 1024
                                          << " KiB), heap grew by at most " << grown / 1024 << " KiB");
    CHECK(frames.size() == 10);
    CHECK(table.senders() == table.capacity());
    CHECK(table.memory_bytes() <= table.capacity() * SenderTable::bytes_per_sender());
    CHECK(table.evictions() == 16000 + 1 - table.capacity());
    CHECK(table.evicted_bytes() == 600 * (16000 + 1 - table.capacity()));
    CHECK(grown < 3 * table.capacity() * SenderTable::bytes_per_sender()); // 1.03 GB before
    std::remove(path.c_str());
}
