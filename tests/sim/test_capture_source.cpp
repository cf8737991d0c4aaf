// CaptureSource: every consumer's playback of a capture. Real capture files written by the
// CaptureWriter, real frames from the encoder; what comes out is cut at whole frames per sender.
#include "core/io/capture_file.h"
#include "core/net/receiver.h"
#include "core/protocol/decoder.h"
#include "core/protocol/encoder.h"
#include "core/sim/capture_source.h"
#include "core/sim/simulated_source.h"
#include "core/sim/simulator.h"
#include "net/net_test_util.h"
#include "protocol/protocol_fixtures.h"

#include <cstdio>
#include <doctest/doctest.h>
#include <memory>
#include <unistd.h>

using namespace axis;

namespace {

std::string temp_path(const char* name) {
    return "/tmp/axis_capture_source_test_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<uint8_t> frame_bytes(uint32_t avatar, uint32_t index) {
    std::vector<uint8_t> out;
    encode_bvh(test::make_bvh(true, false, avatar, "chr0" + std::to_string(avatar), index), out);
    return out;
}

// One chunk of a capture: bytes from a sender at a time, or a boundary (boundary == true).
struct Chunk {
    int64_t time_ns = 0;
    uint16_t port = 0; // 0: a TCP stream
    std::vector<uint8_t> bytes;
    bool boundary = false;
};

void write_capture(const std::string& path, const std::vector<Chunk>& chunks,
                   CaptureTransport transport = CaptureTransport::Tcp) {
    CaptureWriter w;
    REQUIRE(w.open(path, transport));
    for (const Chunk& c : chunks) {
        if (c.boundary) {
            REQUIRE(w.write_boundary(c.time_ns));
        } else {
            REQUIRE(w.write(c.time_ns, c.port ? 0x7f000001 : 0, c.port, c.bytes.data(), c.bytes.size()));
        }
    }
    REQUIRE(w.close());
}

// What a playback yields: the pieces, and each frame as (sender port, avatar, frame index).
struct Played {
    std::vector<CapturePiece> pieces;
    std::vector<std::array<uint32_t, 3>> frames;
    CaptureSourceStats stats;
};

Played play(const std::string& path, const CapturePlayback& playback = {}, size_t max_pieces = 1000) {
    CaptureSource source;
    std::string error;
    REQUIRE_MESSAGE(source.open(path, &error), error);
    source.set_playback(playback);
    Played out;
    CapturePiece piece;
    auto frame = std::make_unique<AnyFrame>();
    while (out.pieces.size() < max_pieces && source.next(piece)) {
        REQUIRE(!piece.bytes.empty());
        size_t covered = 0;
        for (const CaptureFrameRef& f : piece.frames) {
            REQUIRE(f.offset + f.size <= piece.bytes.size());
            CHECK(f.offset >= covered);
            covered = f.offset + f.size;
            REQUIRE(decode(RawFrame{f.kind, piece.bytes.data() + f.offset, f.size}, *frame));
            out.frames.push_back({piece.source_port, frame->avatar_index(), frame->frame_index()});
        }
        out.pieces.push_back(piece);
    }
    out.stats = source.stats();
    return out;
}

std::vector<uint8_t> cat(const std::vector<std::vector<uint8_t>>& parts) {
    std::vector<uint8_t> out;
    for (const auto& p : parts) {
        out.insert(out.end(), p.begin(), p.end());
    }
    return out;
}

std::vector<uint8_t> slice(const std::vector<uint8_t>& v, size_t begin, size_t end) {
    return std::vector<uint8_t>(v.begin() + long(begin), v.begin() + long(std::min(end, v.size())));
}

} // namespace

TEST_CASE("capture source: a half frame left at a reconnect is dropped and counted, never spliced") {
    const std::string path = temp_path("reconnect.axcap");
    const auto a0 = frame_bytes(0, 0), a1 = frame_bytes(0, 1), a2 = frame_bytes(0, 2);
    const auto b0 = frame_bytes(0, 100), b1 = frame_bytes(0, 101);
    write_capture(path, {{0, 0, cat({a0, a1, slice(a2, 0, 400)})},
                         {1000, 0, {}, true},
                         {2000, 0, cat({b0, slice(b1, 0, 300)})},
                         {3000, 0, slice(b1, 300, b1.size())}});
    Played p = play(path);
    using F = std::array<uint32_t, 3>;
    CHECK(p.frames == std::vector<F>{{0, 0, 0}, {0, 0, 1}, {0, 0, 100}, {0, 0, 101}});
    REQUIRE(p.pieces.size() == 3);
    CHECK(p.pieces[0].bytes == cat({a0, a1}));
    CHECK(p.pieces[1].bytes == b0);
    CHECK(p.pieces[2].bytes == b1); // completed by the last chunk, and timed by it
    CHECK(p.pieces[2].time_ns == 3000);
    CHECK(p.stats.boundaries == 1);
    CHECK(p.stats.cut_frames == 1);
    CHECK(p.stats.cut_bytes == 400);
    CHECK(p.stats.tail_bytes == 0);
    CHECK_FALSE(p.stats.damage.any());
    std::remove(path.c_str());
}

TEST_CASE("capture source: three UDP senders' split frames come out whole, one sender per piece") {
    const std::string path = temp_path("senders.axcap");
    std::vector<Chunk> chunks;
    int64_t t = 0;
    for (uint32_t i = 0; i < 10; ++i) {
        std::vector<std::vector<uint8_t>> frames;
        for (uint16_t s = 0; s < 3; ++s) {
            frames.push_back(frame_bytes(s, i));
            chunks.push_back({t++, uint16_t(7000 + s), slice(frames.back(), 0, 700)});
        }
        for (uint16_t s = 0; s < 3; ++s) {
            chunks.push_back({t++, uint16_t(7000 + s), slice(frames[s], 700, frames[s].size())});
        }
    }
    write_capture(path, chunks, CaptureTransport::Udp);
    Played p = play(path);
    REQUIRE(p.frames.size() == 30);
    REQUIRE(p.pieces.size() == 30);
    for (size_t k = 0; k < 30; ++k) {
        const uint32_t sender = uint32_t(k % 3), index = uint32_t(k / 3);
        CHECK(p.frames[k] == std::array<uint32_t, 3>{7000 + sender, sender, index});
        CHECK(p.pieces[k].bytes == frame_bytes(sender, index));
        CHECK(p.pieces[k].source_ipv4 == 0x7f000001);
    }
    CHECK(p.stats.cut_frames == 0);
    std::remove(path.c_str());
}

TEST_CASE("capture source: what lies between frames is kept, so a clean stream comes back byte for byte") {
    const std::string path = temp_path("between.axcap");
    std::vector<uint8_t> stream;
    for (uint32_t i = 0; i < 6; ++i) {
        const auto f = frame_bytes(0, i);
        stream.insert(stream.end(), f.begin(), f.end());
        BvhFrame s = test::make_bvh(false, false, 1, "str", i);
        encode_bvh_string(s, stream, true); // "... ||\r\n": the CR LF are filler, not frame
    }
    std::vector<Chunk> chunks;
    for (size_t at = 0; at < stream.size(); at += 777) {
        chunks.push_back({int64_t(at), 0, slice(stream, at, at + 777)});
    }
    write_capture(path, chunks);
    Played p = play(path);
    CHECK(p.frames.size() == 12);
    std::vector<uint8_t> back;
    for (const CapturePiece& piece : p.pieces) {
        back.insert(back.end(), piece.bytes.begin(), piece.bytes.end());
    }
    CHECK(back == stream);
    std::remove(path.c_str());
}

TEST_CASE("capture source: an incomplete frame at the end is counted, not handed out") {
    const std::string path = temp_path("tail.axcap");
    const auto a = frame_bytes(0, 0), b = frame_bytes(0, 1);
    write_capture(path, {{0, 0, cat({a, slice(b, 0, 500)})}});
    Played p = play(path);
    REQUIRE(p.pieces.size() == 1);
    CHECK(p.pieces[0].bytes == a);
    CHECK(p.stats.tail_bytes == 500);
    CHECK(p.stats.cut_frames == 0);
    std::remove(path.c_str());
}

TEST_CASE("capture source: the original timing, --speed and --fast, and a loop one gap later") {
    const std::string path = temp_path("timing.axcap");
    write_capture(path, {{0, 0, frame_bytes(0, 0)},
                         {1'000'000'000, 0, frame_bytes(0, 1)},
                         {2'000'000'000, 0, frame_bytes(0, 2)}});
    auto due = [&](const CapturePlayback& playback, size_t n) {
        std::vector<int64_t> out;
        for (const CapturePiece& piece : play(path, playback, n).pieces) {
            out.push_back(piece.due_ns);
        }
        return out;
    };
    CHECK(due({}, 10) == std::vector<int64_t>{0, 1'000'000'000, 2'000'000'000});
    CapturePlayback speed;
    speed.speed = 4;
    CHECK(due(speed, 10) == std::vector<int64_t>{0, 250'000'000, 500'000'000});
    CapturePlayback fast;
    fast.fast = true;
    CHECK(due(fast, 10) == std::vector<int64_t>{0, 0, 0});
    CapturePlayback loop;
    loop.loop = true;
    loop.speed = 2;
    loop.loop_gap_ns = 10'000'000;
    CHECK(due(loop, 5) == std::vector<int64_t>{0, 500'000'000, 1'000'000'000, 1'005'000'000, 1'505'000'000});
    std::remove(path.c_str());
}

TEST_CASE("capture source: damage is counted once however often the capture loops") {
    const std::string path = temp_path("damage.axcap");
    write_capture(path,
                  {{0, 0, frame_bytes(0, 0)}, {1000, 0, frame_bytes(0, 1)}, {2000, 0, frame_bytes(0, 2)}});
    {
        // A flipped byte in the second chunk's payload: its checksum fails.
        std::FILE* f = std::fopen(path.c_str(), "r+b");
        REQUIRE(f);
        const long second_payload =
            long(kCaptureHeaderSize + 2 * kCaptureChunkHeaderSize + frame_bytes(0, 0).size());
        REQUIRE(std::fseek(f, second_payload + 100, SEEK_SET) == 0);
        const int c = std::fgetc(f);
        REQUIRE(std::fseek(f, second_payload + 100, SEEK_SET) == 0);
        std::fputc(c ^ 0x55, f);
        std::fclose(f);
    }
    Played once = play(path);
    using F = std::array<uint32_t, 3>;
    CHECK(once.frames == std::vector<F>{{0, 0, 0}, {0, 0, 2}});
    CHECK(once.stats.damage.chunks == 1);
    CapturePlayback loop;
    loop.loop = true;
    Played looped = play(path, loop, 6);
    CHECK(looped.frames.size() == 6);
    CHECK(looped.stats.passes == 3);
    CHECK(looped.stats.damage.chunks == 1);
    CHECK(looped.stats.damage.bytes_skipped == once.stats.damage.bytes_skipped);
    std::remove(path.c_str());
}

TEST_CASE("simulated session: a capture plays its frames, then ends saying what it lost, as the CLI does") {
    const std::string path = temp_path("session.axcap");
    const auto a0 = frame_bytes(0, 0), a1 = frame_bytes(0, 1), a2 = frame_bytes(0, 2);
    write_capture(path, {{0, 0, cat({a0, a1, slice(a2, 0, 400)})},
                         {1000, 0, {}, true},
                         {2000, 0, frame_bytes(0, 100)},
                         {3000, 0, frame_bytes(0, 101)},
                         {4000, 0, frame_bytes(0, 102)}});
    {
        // A flipped byte in the payload of the chunk of frame 101: its checksum fails.
        std::FILE* f = std::fopen(path.c_str(), "r+b");
        REQUIRE(f);
        const long payload = long(kCaptureHeaderSize + 4 * kCaptureChunkHeaderSize + 2 * a0.size() + 400 +
                                  frame_bytes(0, 100).size());
        REQUIRE(std::fseek(f, payload + 100, SEEK_SET) == 0);
        const int c = std::fgetc(f);
        REQUIRE(std::fseek(f, payload + 100, SEEK_SET) == 0);
        std::fputc(c ^ 0x55, f);
        std::fclose(f);
    }
    const Played direct = play(path);
    using F = std::array<uint32_t, 3>;
    REQUIRE(direct.frames == std::vector<F>{{0, 0, 0}, {0, 0, 1}, {0, 0, 100}, {0, 0, 102}});
    REQUIRE(direct.stats.cut_frames == 1);
    REQUIRE(direct.stats.damage.chunks == 1);
    const std::string lost = damage_summary(direct.stats);
    CHECK(lost.find("1 incomplete frame(s) (400 bytes) dropped at connection boundaries") !=
          std::string::npos);
    CHECK(lost.find("1 damaged chunk(s)") != std::string::npos);

    SimulatorConfig sim;
    sim.source = SimSource::Capture;
    sim.path = path;
    sim.loop = false;
    sim.capture_fast = true;
    ReceiverConfig rc;
    rc.transport = Transport::Simulated;
    rc.source = simulated_source(sim);
    Receiver rx;
    std::string error;
    REQUIRE_MESSAGE(rx.start(rc, &error), error);
    std::string reason;
    REQUIRE(test::wait_until(
        [&] {
            ReceiverEvent ev;
            while (rx.poll_event(ev)) {
                if (ev.type == ReceiverEventType::Disconnected) {
                    reason = std::string(ev.message_view());
                }
            }
            return !reason.empty();
        },
        5000));
    rx.stop();
    CHECK(reason == "simulator source ended" + lost);
    CHECK(rx.stats().frames == direct.frames.size());
    BvhFrame last;
    REQUIRE(rx.latest_bvh(0, last));
    CHECK(last.frame_index == 102);
    std::remove(path.c_str());
}

TEST_CASE("capture source: a raw stream file is one sender without times") {
    const std::string path = temp_path("raw.bin");
    std::vector<uint8_t> stream;
    for (uint32_t i = 0; i < 100; ++i) { // more than one read block
        const auto f = frame_bytes(0, i);
        stream.insert(stream.end(), f.begin(), f.end());
    }
    REQUIRE(stream.size() > CaptureSource::kRawBlock);
    const auto whole = stream;
    stream.resize(stream.size() + 10, 0xDD); // not a frame yet
    stream.back() = 0xFF;
    {
        std::FILE* f = std::fopen(path.c_str(), "wb");
        REQUIRE(f);
        std::fwrite(stream.data(), 1, stream.size(), f);
        std::fclose(f);
    }
    CaptureSource source;
    REQUIRE(source.open(path));
    CHECK_FALSE(source.is_capture());
    CapturePiece piece;
    std::vector<uint8_t> back;
    size_t frames = 0;
    while (source.next(piece)) {
        CHECK(piece.time_ns == 0);
        CHECK(piece.source_port == 0);
        back.insert(back.end(), piece.bytes.begin(), piece.bytes.end());
        frames += piece.frames.size();
    }
    CHECK(frames == 100);
    CHECK(back.size() + source.stats().tail_bytes == stream.size());
    CHECK(std::vector<uint8_t>(back.begin(), back.begin() + long(whole.size())) == whole);
    std::remove(path.c_str());
}

TEST_CASE("simulator: a capture piece too big for one datagram is cut at a frame's start") {
    const std::string path = temp_path("big.axcap");
    std::vector<std::vector<uint8_t>> frames;
    for (uint32_t i = 0; i < 60; ++i) {
        frames.push_back(frame_bytes(0, i));
    }
    const auto all = cat(frames);
    REQUIRE(all.size() > 65507);
    write_capture(path, {{0, 7004, all}}, CaptureTransport::Udp);
    SimulatorConfig c;
    c.source = SimSource::Capture;
    c.path = path;
    c.loop = false;
    Simulator sim;
    std::string error;
    REQUIRE_MESSAGE(sim.open(c, &error), error);
    SimBatch batch;
    REQUIRE(sim.next(batch));
    CHECK(batch.bytes == all);
    REQUIRE(batch.packets.size() == 2);
    CHECK(batch.packets[0].offset == 0);
    CHECK(batch.packets[0].size <= 65507);
    CHECK(batch.packets[0].size % frames[0].size() == 0); // the frames are all the same size
    CHECK(batch.packets[1].offset == batch.packets[0].size);
    CHECK(batch.packets[0].size + batch.packets[1].size == all.size());
    CHECK_FALSE(sim.next(batch));
    std::remove(path.c_str());
}
