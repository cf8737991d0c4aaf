// The incremental framer on real byte streams: chunking invariance, resynchronisation, command
// packets, generation-C trailers, string frames, bounded buffering and stats.
#include "protocol/protocol_fixtures.h"
#include "support/alloc_counter.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

using namespace axis;
using namespace axis::test;

namespace {

Bytes old_command_pack() {
    Bytes b(64, 0);
    b[0] = 0xFF;
    b[1] = 0xAA;
    b[2] = 0x05; // CmdId
    b[62] = 0xFF;
    b[63] = 0xBB;
    return b;
}

Bytes new_command_pack(uint32_t data_bytes) {
    Bytes b(16 + data_bytes, 0x5A);
    b[0] = 0xFF;
    b[1] = 0xAA;
    b[2] = 1; // CommandType
    b[3] = 0;
    b[4] = 0xE9; // CommandId 1001
    b[5] = 0x03;
    for (int i = 0; i < 4; ++i) {
        b[size_t(6 + i)] = uint8_t(data_bytes >> (8 * i));
        b[size_t(10 + i)] = 0;
    }
    b[14] = 0xFF;
    b[15] = 0xBB;
    return b;
}

// A remote-control message (protocol.md section 14) around `json`.
Bytes remote_command(std::string_view json) {
    Bytes b = {0xDF, 0xD4, 0x4A, 0x00, 0, 0, 0, 0};
    for (int i = 0; i < 4; ++i) {
        b[size_t(4 + i)] = uint8_t(json.size() >> (8 * i));
    }
    append(b, json);
    b.push_back(0xDF);
    b.push_back(0xE4);
    return b;
}

// Frames of every kind, several avatars (one Chinese name, one 32-byte name), command packets and
// filler in between: the reference stream for the chunking tests.
struct Mixed {
    Bytes stream;
    std::vector<Bytes> frames; // what must come out, in order
};

Mixed mixed_stream() {
    Mixed m;
    auto add = [&m](const Bytes& frame) {
        append(m.stream, frame);
        m.frames.push_back(frame);
    };
    const std::string full = "ABCDEFGHIJKLMNOPQRSTUVWXYZ012345";
    for (uint32_t i = 0; i < 6; ++i) {
        add(encode(make_bvh(true, false, 0, "chr00", i, 1)));
        add(encode(make_bvh(false, true, 1, "演员一", i, 2)));
        add(encode(make_bvh(i % 2 == 0, i % 3 == 0, 2, full, i, 3)));
        if (i == 1) {
            append(m.stream, old_command_pack());
        }
        if (i == 2) {
            append(m.stream, new_command_pack(40));
        }
        Bytes c;
        encode_calc(make_calc(0xFE, 59, 0, "chr00", i), c);
        add(c);
        Bytes l;
        encode_calc_legacy(make_legacy_calc(59, 2, 1, "Avatar01", i), l);
        add(l);
        Bytes s;
        encode_bvh_string(make_bvh(true, false, 3, "演员一", i, 4), s, i % 2 == 0);
        append(m.stream, s);
        m.frames.emplace_back(s.begin(), s.end() - (i % 2 == 0 ? 2 : 0)); // the CRLF is not framed
        if (i % 2 == 1) {
            m.stream.push_back(0); // an emulator's NUL after the literal
        }
        BvhFrame c2 = make_bvh(true, false, 4, "v2", i, 5);
        c2.version = kVersionGenC;
        c2.generation = HeaderGeneration::C;
        add(encode(c2));
    }
    return m;
}

void check_frames(const FramedOutput& out, const std::vector<Bytes>& expect) {
    REQUIRE(out.frames.size() == expect.size());
    for (size_t i = 0; i < expect.size(); ++i) {
        CAPTURE(i);
        CAPTURE(out.frames[i].size());
        CAPTURE(expect[i].size());
        CHECK(out.frames[i] == expect[i]);
    }
}

} // namespace

TEST_CASE("framer: one byte at a time, random chunks and one buffer give identical frames") {
    Mixed m = mixed_stream();
    FramedOutput whole = run_whole(m.stream);
    check_frames(whole, m.frames);
    CHECK(whole.stats.frames == m.frames.size());
    CHECK(whole.stats.bytes == m.stream.size());
    CHECK(whole.stats.command_packets == 2);
    CHECK(whole.stats.resyncs == 0);
    CHECK(whole.stats.bytes_skipped == 0);
    CHECK(whole.buffered == 0);

    FramedOutput bytewise = run_framer(m.stream, [](size_t) { return size_t(1); });
    check_frames(bytewise, m.frames);
    CHECK(bytewise.kinds == whole.kinds);
    CHECK(bytewise.stats.command_packets == 2);
    CHECK(bytewise.stats.bytes_skipped == 0);

    for (uint32_t seed : {1u, 2u, 3u, 4u}) {
        Rng rng(seed);
        FramedOutput chunked = run_framer(m.stream, [&rng](size_t) { return size_t(1 + rng.next() % 3000); });
        check_frames(chunked, m.frames);
        CHECK(chunked.kinds == whole.kinds);
        CHECK(chunked.stats.frames == whole.stats.frames);
        CHECK(chunked.stats.resyncs == whole.stats.resyncs);
    }
    // Kinds come out right.
    CHECK(whole.kinds[0] == FrameKind::Bvh);
    CHECK(whole.kinds[3] == FrameKind::Calc);
    CHECK(whole.kinds[4] == FrameKind::CalcLegacy);
    CHECK(whole.kinds[5] == FrameKind::BvhString);
}

TEST_CASE("framer: garbage between frames, corrupt token2, DataCount 65535, mid-frame start") {
    Bytes a = encode(make_bvh(true, false, 0, "chr00", 1));
    Bytes b = encode(make_bvh(false, false, 1, "chr01", 2));
    Bytes c;
    encode_calc(make_calc(0xFE), c);
    Bytes stream;
    // Starts in the middle of a frame.
    append(stream, Bytes(a.begin() + 700, a.end()));
    append(stream, a);
    append(stream, std::string_view("garbage \x01\x02\xff\xff\xcf"));
    append(stream, b);
    // Corrupt token2: a copy of b with its second token broken, then the real b.
    Bytes broken = b;
    broken[63] = 0x00;
    append(stream, broken);
    append(stream, c);
    // DataCount 65535 must not swallow what follows.
    Bytes huge = a;
    huge[6] = 0xFF;
    huge[7] = 0xFF;
    append(stream, Bytes(huge.begin(), huge.begin() + 64));
    append(stream, b);
    // Unknown token.
    append(stream, from_hex("ffd4 00000000 0000"));
    append(stream, c);

    for (size_t chunk : {size_t(1), size_t(7), size_t(1000), stream.size()}) {
        CAPTURE(chunk);
        FramedOutput out = run_framer(stream, [chunk](size_t) { return chunk; });
        check_frames(out, {a, b, c, b, c});
        CHECK(out.stats.resyncs >= 5);
        CHECK(out.stats.bytes_skipped ==
              stream.size() - 2 * a.size() - 2 * b.size() - 2 * c.size() + a.size());
        CHECK(out.buffered == 0);
    }
}

TEST_CASE("framer: a truncated final frame is not reported, and completes when the rest arrives") {
    Bytes a = encode(make_bvh(true, false));
    Bytes stream = a;
    append(stream, Bytes(a.begin(), a.begin() + 1000));
    FramedOutput out = run_whole(stream);
    CHECK(out.frames.size() == 1);
    CHECK(out.buffered == 1000);
    CHECK(out.stats.bytes_skipped == 0);

    Framer framer;
    RawFrame raw;
    framer.feed(a.data(), 1000);
    CHECK_FALSE(framer.next(raw));
    framer.feed(a.data() + 1000, a.size() - 1000);
    REQUIRE(framer.next(raw));
    CHECK(Bytes(raw.data, raw.data + raw.size) == a);
    CHECK_FALSE(framer.next(raw));
}

TEST_CASE("framer: command packets, every layout, skipped whole and counted") {
    Bytes a = encode(make_bvh(false, false, 0, "chr00", 1));
    Bytes stream;
    append(stream, old_command_pack());
    append(stream, a);
    append(stream, new_command_pack(uint32_t(kMaxCommandDataBytes)));
    append(stream, a);
    append(stream, new_command_pack(0));
    append(stream, a);
    append(stream, remote_command(R"({"Command":"ZeroPosition","Index":2143083897,"Type":"Command"})"));
    append(stream, a);
    for (size_t chunk : {size_t(1), size_t(13), size_t(4096), stream.size()}) {
        FramedOutput out = run_framer(stream, [chunk](size_t) { return chunk; });
        check_frames(out, {a, a, a, a});
        CHECK(out.stats.command_packets == 3); // 0xAAFF
        CHECK(out.stats.remote_messages == 1); // 0xD4DF, handed to the remote-control sink
        CHECK(out.stats.bytes_skipped == 0);
        CHECK(out.stats.resyncs == 0);
    }
}

TEST_CASE("framer: implausible command headers are garbage and swallow no frame") {
    Bytes a = encode(make_bvh(false, false, 0, "chr00", 1));
    Bytes s;
    encode_bvh_string(make_bvh(true, false, 1, "Avatar01", 0, 1), s, true);
    const Bytes s_body(s.begin(), s.end() - 2);
    Bytes stream;
    std::vector<Bytes> expect;
    auto frames = [&](int count) {
        for (int i = 0; i < count; ++i) {
            append(stream, i % 5 == 4 ? s : a);
            expect.push_back(i % 5 == 4 ? s_body : a);
        }
    };
    // A CommandPackHeader announcing 1 MiB, then 250 frames (the issue's live loss: 200 of 250).
    Bytes big = new_command_pack(0);
    big[6] = 0;
    big[7] = 0;
    big[8] = 0x10; // 1 MiB
    append(stream, big);
    frames(250);
    // A plausible size whose payload holds a frame: the frame wins.
    Bytes holder = new_command_pack(uint32_t(a.size() + 40));
    std::memcpy(holder.data() + 16 + 20, a.data(), a.size());
    append(stream, Bytes(holder.begin(), holder.begin() + 16 + 20));
    expect.push_back(a);
    append(stream, a);
    append(stream, Bytes(20, 0x5A));
    frames(3);
    // A remote-control header announcing 1 MiB, and one whose trailer is missing.
    Bytes remote = remote_command("{}");
    remote[6] = 0x10;
    append(stream, Bytes(remote.begin(), remote.begin() + 8));
    frames(5);
    Bytes no_trailer = remote_command(R"({"Type":"Response"})");
    no_trailer.back() = 0;
    append(stream, no_trailer);
    frames(5);
    for (size_t chunk : {size_t(1), size_t(97), stream.size()}) {
        CAPTURE(chunk);
        FramedOutput out = run_framer(stream, [chunk](size_t) { return chunk; });
        check_frames(out, expect);
        CHECK(out.stats.command_packets == 0);
        CHECK(out.stats.resyncs == 5);
        CHECK(out.stats.bytes_skipped == 16 + (16 + 20) + 20 + 8 + no_trailer.size());
    }
}

TEST_CASE("framer: generation-C trailing sections are framed with the frame") {
    BvhFrame f = make_bvh(true, false, 0, "v2", 1);
    f.version = kVersionGenCGrounding;
    f.generation = HeaderGeneration::C;
    f.raw58 = 0x40000000; // grounding info present
    Bytes frame = encode(f);
    // Replace the empty sections with 2 rigid bodies, 1 groundable point and 3 grounding bones.
    frame.resize(1480);
    auto u32 = [&frame](uint32_t v) {
        for (int i = 0; i < 4; ++i) {
            frame.push_back(uint8_t(v >> (8 * i)));
        }
    };
    u32(2);
    frame.insert(frame.end(), 2 * 44, 0xDD); // record bytes that look like tokens
    u32(1);
    frame.insert(frame.end(), 128, 0xFF);
    u32(3);
    frame.insert(frame.end(), 12, 0x01);
    REQUIRE(frame.size() == 1480 + 4 + 88 + 4 + 128 + 4 + 12);
    Bytes next = encode(make_bvh(true, false, 1, "b", 2));
    Bytes stream = frame;
    append(stream, next);
    for (size_t chunk : {size_t(1), size_t(1481), stream.size()}) {
        FramedOutput out = run_framer(stream, [chunk](size_t) { return chunk; });
        check_frames(out, {frame, next});
        CHECK(out.stats.bytes_skipped == 0);
    }
    BvhFrame d;
    REQUIRE(decode_bvh(frame.data(), frame.size(), d));
    CHECK(d.generation == HeaderGeneration::C);
    CHECK(d.data_count == 354);
    // Without the grounding flag only the rigid-body section belongs to the frame.
    f.raw58 = 0;
    Bytes plain = encode(f);
    CHECK(plain.size() == 1484);
}

TEST_CASE("framer: string frames with and without CRLF, interleaved with binary") {
    Bytes s1, s2;
    encode_bvh_string(make_bvh(true, false, 0, "Avatar00", 0, 1), s1, true);
    encode_bvh_string(make_bvh(false, false, 1, "演员一", 0, 2), s2, false);
    Bytes a = encode(make_bvh(true, false, 2, "chr02"));
    Bytes stream;
    append(stream, s1);
    append(stream, s2);
    append(stream, std::string_view("\r\n"));
    append(stream, a);
    append(stream, s1);
    append(stream, s1);
    // The frames exclude the CRLF filler.
    Bytes s1_body(s1.begin(), s1.end() - 2);
    for (size_t chunk : {size_t(1), size_t(100), stream.size()}) {
        FramedOutput out = run_framer(stream, [chunk](size_t) { return chunk; });
        check_frames(out, {s1_body, s2, a, s1_body, s1_body});
        CHECK(out.stats.bytes_skipped == 0);
        CHECK(out.stats.resyncs == 0);
        CHECK(out.buffered == 0); // the final CRLF is filler, dropped at once
    }
}

TEST_CASE("framer: a string stream joined mid-frame resynchronises on the next frame") {
    Bytes s;
    encode_bvh_string(make_bvh(true, false, 0, "Avatar00", 0, 1), s, true);
    Bytes stream(s.begin() + 37, s.end()); // starts inside the values
    append(stream, s);
    FramedOutput out = run_whole(stream);
    REQUIRE(out.frames.size() == 1);
    CHECK(out.frames[0] == Bytes(s.begin(), s.end() - 2));
    CHECK(out.stats.resyncs == 1);
    CHECK(out.stats.bytes_skipped == s.size() - 37);
}

TEST_CASE("framer: binary bytes are never taken for a string frame, nor text for binary") {
    // A float payload full of ASCII digits and spaces still frames as binary.
    BvhFrame f = make_bvh(true, false);
    const char* text = "0 A 1 2 3 ||";
    for (int i = 0; i < 354; ++i) {
        std::memcpy(&f.values[size_t(i)], text + (i % 3) * 4, 4);
    }
    Bytes a = encode(f);
    Bytes s;
    encode_bvh_string(make_bvh(true, false, 0, "\xCF\x80name"), s, true); // UTF-8 "πname": 0xCF lead byte
    Bytes stream = a;
    append(stream, s);
    append(stream, a);
    FramedOutput out = run_framer(stream, [](size_t) { return size_t(1); });
    REQUIRE(out.frames.size() == 3);
    CHECK(out.kinds[0] == FrameKind::Bvh);
    CHECK(out.kinds[1] == FrameKind::BvhString);
    CHECK(out.kinds[2] == FrameKind::Bvh);
    CHECK(out.frames[0] == a);
    CHECK(out.frames[2] == a);
    CHECK(out.stats.bytes_skipped == 0);
}

TEST_CASE("framer: the buffer stays bounded whatever is fed") {
    Framer framer;
    Bytes junk(200000);
    Rng rng(77);
    for (auto& b : junk) {
        b = uint8_t(rng.next());
    }
    // Absurd headers: huge DataCount / data_size, repeated.
    for (size_t at = 0; at + 64 < junk.size(); at += 5000) {
        junk[at] = 0xFF;
        junk[at + 1] = (at / 5000) % 2 ? 0xDD : 0x88;
        junk[at + 6] = 0xFF;
        junk[at + 7] = 0xFF;
        junk[at + 8] = 0xFF;
        junk[at + 62] = 0xFF;
        junk[at + 63] = (at / 5000) % 2 ? 0xEE : 0x99;
    }
    RawFrame raw;
    size_t max_buffered = 0;
    for (size_t at = 0; at < junk.size(); at += 4096) {
        framer.feed(junk.data() + at, std::min<size_t>(4096, junk.size() - at));
        while (framer.next(raw)) {
        }
        max_buffered = std::max(max_buffered, framer.buffered());
    }
    CHECK(max_buffered <= Framer::kMaxBuffer);
    Bytes a = encode(make_bvh(true, false));
    framer.feed(a.data(), a.size());
    bool found = false;
    while (framer.next(raw)) {
        found = found || (raw.size == a.size() && std::memcmp(raw.data, a.data(), a.size()) == 0);
    }
    CHECK(found);
    // A huge single feed is taken in place and framed completely.
    Bytes many;
    for (int i = 0; i < 200; ++i) {
        append(many, a);
    }
    Framer f2;
    f2.feed(many.data(), many.size());
    int n = 0;
    while (f2.next(raw)) {
        ++n;
    }
    CHECK(n == 200);
}

TEST_CASE("framer: feeding again before draining keeps the earlier bytes") {
    Bytes a = encode(make_bvh(true, false, 0, "a", 1));
    Bytes b = encode(make_bvh(true, false, 0, "b", 2));
    Framer framer;
    Bytes first = a, second = b;
    framer.feed(first.data(), first.size());
    framer.feed(second.data(), second.size()); // copies what is left of `first`
    std::fill(first.begin(), first.end(), 0);  // so `first` may go away now
    RawFrame raw;
    std::vector<Bytes> frames;
    while (framer.next(raw)) {
        frames.emplace_back(raw.data, raw.data + raw.size);
    }
    REQUIRE(frames.size() == 2);
    CHECK(frames[0] == a);
    CHECK(frames[1] == b);
    CHECK(framer.stats().bytes_skipped == 0);
}

TEST_CASE("framer: steady-state framing and decoding do not allocate") {
    Mixed m = mixed_stream();
    Framer framer;
    AnyFrame frame;
    RawFrame raw;
    framer.feed(m.stream.data(), m.stream.size()); // warm up
    while (framer.next(raw)) {
    }
    AllocationScope scope;
    for (int round = 0; round < 3; ++round) {
        for (size_t at = 0; at < m.stream.size(); at += 1024) {
            framer.feed(m.stream.data() + at, std::min<size_t>(1024, m.stream.size() - at));
            while (framer.next(raw)) {
                REQUIRE(decode(raw, frame));
            }
        }
    }
    CHECK(scope.count() == 0);
    CHECK(framer.stats().frames == 4 * m.frames.size());
}

TEST_CASE("decode() dispatches every kind into AnyFrame") {
    Mixed m = mixed_stream();
    Framer framer;
    framer.feed(m.stream.data(), m.stream.size());
    RawFrame raw;
    AnyFrame f;
    std::vector<std::string> names;
    while (framer.next(raw)) {
        std::string err;
        REQUIRE(decode(raw, f, &err));
        CHECK(f.kind == raw.kind);
        names.emplace_back(f.avatar_name());
    }
    CHECK(names[0] == "chr00");
    CHECK(names[1] == "演员一");
    CHECK(names[2] == "ABCDEFGHIJKLMNOPQRSTUVWXYZ012345");
    CHECK(names[4] == "Avatar01");
    CHECK(names[5] == "演员一");
}

TEST_CASE("framer: random garbage of any bytes between random frames loses no frame") {
    for (uint32_t seed = 1; seed <= 25; ++seed) {
        CAPTURE(seed);
        Rng rng(seed);
        Bytes stream;
        std::vector<Bytes> expect;
        for (int i = 0; i < 30; ++i) {
            Bytes g(rng.next() % 200);
            for (auto& b : g) {
                b = uint8_t(rng.next());
            }
            Bytes f;
            const uint32_t kind = rng.next() % 4;
            // Text right before a string frame would read as part of it (digits as its avatar
            // index, "7 A " as a candidate whose rejection covers it): that ambiguity is inherent
            // to the text format, so the garbage ends the way senders end a line.
            if (kind == 3 && !g.empty()) {
                g.back() = '\n';
            }
            append(stream, g);
            switch (kind) {
            case 0:
                f = encode(
                    make_bvh(rng.next() & 1, rng.next() & 1, rng.next() % 4, "chr", uint32_t(i), seed));
                break;
            case 1:
                encode_calc(make_calc(rng.next() & 0xFF, int(rng.next() % 60), 0, "c", uint32_t(i), seed), f);
                break;
            case 2:
                encode_calc_legacy(make_legacy_calc(int(rng.next() % 60), int(rng.next() % 3)), f);
                break;
            default:
                encode_bvh_string(make_bvh(true, false, 1, "演员一", uint32_t(i), seed), f, false);
                break;
            }
            append(stream, f);
            expect.push_back(f);
        }
        FramedOutput whole = run_whole(stream);
        FramedOutput small = run_framer(stream, [&rng](size_t) { return size_t(1 + rng.next() % 50); });
        check_frames(whole, expect);
        check_frames(small, expect);
        CHECK(whole.stats.bytes_skipped == small.stats.bytes_skipped);
    }
}

namespace {

// Streams made of the pieces that keep string candidates alive or kill them late: digits, names
// that are also values, separator runs, bars, bytes that start binary packets, and real frames
// of every kind with and without the garbage glued to them.
Bytes token_soup(Rng& rng, size_t pieces, std::vector<Bytes>& frames) {
    static const char* kWords[] = {"1",      "23", "a",  "nan",         "Fa", "x",
                                   "-1.5e3", "|",  "||", "12345678901", "Av", "e"};
    Bytes s1, s2;
    encode_bvh_string(make_bvh(true, false, 0, "Av", 0, 1), s1, false);
    encode_bvh_string(make_bvh(false, false, 1, "\xCF\x80", 0, 2), s2, false);
    const Bytes b = encode(make_bvh(true, false, 2, "chr02", 3));
    Bytes stream;
    for (size_t i = 0; i < pieces; ++i) {
        const uint32_t r = rng.next();
        switch (r % 16) {
        case 0:
            append(stream, (r >> 4) % 2 ? s1 : s2);
            break;
        case 1:
            append(stream, b);
            break;
        case 2:
            stream.insert(stream.end(), (r >> 4) % 8 == 0 ? 300 : 1 + (r >> 4) % 3, ' ');
            break;
        case 3:
            stream.push_back((r >> 4) % 3 == 0 ? '\t' : (r >> 4) % 3 == 1 ? 0 : '\n');
            break;
        case 4:
            stream.push_back(uint8_t((const uint8_t[]){0xFF, 0xCF, 0xDF, 0xDD, 0xD4}[(r >> 4) % 5]));
            break;
        case 5:
            // A run of "1 a" long enough to exceed the value count, ending in a frame's tail.
            for (uint32_t k = 0, n = 100 + (r >> 4) % 400; k < n; ++k) {
                append(stream, (r >> 13) % 5 == 0 && k % 7 == 3 ? std::string_view("12 nan ")
                                                                : std::string_view("1 a "));
            }
            if ((r >> 12) % 2 == 0) {
                append(stream, std::string_view("||"));
            }
            break;
        default:
            append(stream, std::string_view(kWords[(r >> 4) % 12]));
            if ((r >> 8) % 4 != 0) {
                stream.push_back(' ');
            }
            break;
        }
    }
    (void)frames;
    return stream;
}

FramedOutput run_reference(const Bytes& stream) {
    FramedOutput out;
    Framer framer(true);
    framer.feed(stream.data(), stream.size());
    RawFrame raw;
    while (framer.next(raw)) {
        out.kinds.push_back(raw.kind);
        out.frames.emplace_back(raw.data, raw.data + raw.size);
    }
    out.stats = framer.stats();
    out.buffered = framer.buffered();
    return out;
}

} // namespace

TEST_CASE("framer: the linear scan emits exactly what scanning every candidate afresh emits") {
    // The skips and the shared value runs must never pass over a frame the grammar accepts: the
    // exhaustive (quadratic) framer is the reference, on streams built to stress both.
    size_t frames = 0, skipped = 0;
    for (uint32_t seed = 1; seed <= 60; ++seed) {
        CAPTURE(seed);
        Rng rng(seed);
        std::vector<Bytes> unused;
        const Bytes stream = token_soup(rng, 400, unused);
        const FramedOutput ref = run_reference(stream);
        for (size_t chunk : {size_t(1), size_t(7), size_t(1500), stream.size()}) {
            CAPTURE(chunk);
            FramedOutput out = run_framer(stream, [chunk](size_t) { return chunk; });
            REQUIRE(out.frames.size() == ref.frames.size());
            CHECK(out.frames == ref.frames);
            CHECK(out.kinds == ref.kinds);
            CHECK(out.stats.bytes_skipped == ref.stats.bytes_skipped);
            CHECK(out.stats.resyncs == ref.stats.resyncs);
            CHECK(out.buffered == ref.buffered);
        }
        frames += ref.frames.size();
        skipped += ref.stats.bytes_skipped;
    }
    MESSAGE("frames compared: " << frames << ", garbage bytes: " << skipped);
    CHECK(frames > 100);
}

TEST_CASE("framer: no string frame starts inside a rejected one") {
    // "1 a" repeated past the value limit, then "||": every later candidate is the rejected
    // candidate's tail (a value read as an index, the next as a name), so none is a frame.
    Bytes stream;
    for (int k = 0; k < 1000; ++k) {
        append(stream, std::string_view("1 a "));
    }
    append(stream, std::string_view("||"));
    const FramedOutput ref = run_reference(stream);
    CHECK(ref.frames.empty());
    for (size_t chunk : {size_t(1), size_t(64), stream.size()}) {
        FramedOutput out = run_framer(stream, [chunk](size_t) { return chunk; });
        CHECK(out.frames.empty());
        CHECK(out.stats.bytes_skipped == ref.stats.bytes_skipped);
    }
    // A value no number is written with ends the frame that holds it, not where a frame starts:
    // the next frame after the line end is found, nothing in between.
    Bytes bad, good;
    append(bad, std::string_view("0 chr00 1.5 500000 7up 2.5 3.5 ||\r\n"));
    encode_bvh_string(make_bvh(true, false, 0, "chr00", 0, 1), good, true);
    append(bad, good);
    for (size_t chunk : {size_t(1), size_t(5), bad.size()}) {
        FramedOutput out = run_framer(bad, [chunk](size_t) { return chunk; });
        REQUIRE(out.frames.size() == 1);
        CHECK(out.frames[0] == Bytes(good.begin(), good.end() - 2));
        CHECK(run_reference(bad).frames == out.frames);
    }
}

TEST_CASE("string frames: every platform's NaN and infinity, and hexadecimal floats, decode") {
    const char* text = "3 chr03 -nan(ind) 1.#QNAN -1.#IND 1.#INF -1.#INF00 1.#QNAN0 0x1p3 -0X1.8P1 nan inf "
                       "-infinity NaN 1e-400 1e400 +2.5 ||";
    const Bytes bytes(text, text + std::strlen(text));
    FramedOutput out = run_whole(bytes);
    REQUIRE(out.frames.size() == 1);
    BvhFrame f;
    std::string error;
    REQUIRE(decode_bvh_string(out.frames[0].data(), out.frames[0].size(), f, &error));
    CHECK(f.avatar_index == 3);
    CHECK(f.avatar_name.view() == "chr03");
    REQUIRE(f.data_count == 15);
    for (int k : {0, 1, 2, 5, 8, 11}) {
        CHECK(std::isnan(f.values[size_t(k)]));
    }
    CHECK(f.values[3] == HUGE_VALF);
    CHECK(f.values[4] == -HUGE_VALF);
    CHECK(f.values[6] == 8.0f);
    CHECK(f.values[7] == -3.0f);
    CHECK(f.values[9] == HUGE_VALF);
    CHECK(f.values[10] == -HUGE_VALF);
    CHECK(f.values[12] == 0.0f);
    CHECK(f.values[13] == HUGE_VALF);
    CHECK(f.values[14] == 2.5f);
    // A value spelling is never a name: "5 1.#QNAN ..." is the tail of a frame, not avatar 5.
    const char* tail = "5 1.#QNAN 2 3 ||\r\n6 -nan(ind) 1 ||\r\n7 nan 1 ||";
    CHECK(run_whole(Bytes(tail, tail + std::strlen(tail))).frames.empty());
}
