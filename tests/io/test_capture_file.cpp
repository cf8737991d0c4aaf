#include "core/io/capture_file.h"

#include <cstdio>
#include <cstring>
#include <doctest/doctest.h>
#include <unistd.h>
#include <vector>

using namespace axis;

namespace {
std::string temp_path(const char* name) {
    return "/tmp/axis_capture_test_" + std::to_string(::getpid()) + "_" + name;
}
std::vector<uint8_t> file_bytes(const std::string& path) {
    std::vector<uint8_t> out;
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        int c;
        while ((c = std::fgetc(f)) != EOF) {
            out.push_back(uint8_t(c));
        }
        std::fclose(f);
    }
    return out;
}
void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    REQUIRE(f);
    REQUIRE(std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size());
    REQUIRE(std::fclose(f) == 0);
}

// `count` chunks of 100 bytes each whose every byte is the chunk's number.
void write_numbered(const std::string& path, int count) {
    CaptureWriter w;
    REQUIRE(w.open(path, CaptureTransport::Tcp));
    for (int i = 0; i < count; ++i) {
        std::vector<uint8_t> payload(100, uint8_t(i));
        REQUIRE(w.write(int64_t(i) * 1000, 0, 0, payload.data(), payload.size()));
    }
    REQUIRE(w.close());
}

// The chunk numbers read back from `path`.
std::vector<int> read_numbered(const std::string& path, CaptureDamage* damage = nullptr) {
    CaptureReader r;
    std::string error;
    REQUIRE_MESSAGE(r.open(path, &error), error);
    std::vector<int> got;
    CaptureChunk c;
    while (r.next(c, &error)) {
        REQUIRE(c.bytes.size() == 100);
        got.push_back(c.bytes[0]);
    }
    CHECK_FALSE(r.read_failed());
    if (damage) {
        *damage = r.damage();
    }
    return got;
}

std::vector<int> all_but(int count, int missing) {
    std::vector<int> out;
    for (int i = 0; i < count; ++i) {
        if (i != missing) {
            out.push_back(i);
        }
    }
    return out;
}

uint32_t le32(const std::vector<uint8_t>& b, size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}
} // namespace

TEST_CASE("capture: the checksum is the standard CRC-32") {
    const char* text = "123456789";
    CHECK(capture_crc32(reinterpret_cast<const uint8_t*>(text), 9) == 0xCBF43926u);
}

TEST_CASE("capture: chunks, times and senders round-trip; the layout is the documented one") {
    const std::string path = temp_path("a.axcap");
    std::vector<uint8_t> big(kCaptureMaxChunk + 10);
    for (size_t i = 0; i < big.size(); ++i) {
        big[i] = uint8_t(i * 7);
    }
    {
        CaptureWriter w;
        REQUIRE(w.open(path, CaptureTransport::Udp));
        const uint8_t a[] = {0xff, 0xdd, 1, 2};
        REQUIRE(w.write(1000000, 0x7f000001, 7004, a, sizeof a));
        REQUIRE(w.write(3500000, 0x0a000002, 50000, big.data(), big.size())); // split into two chunks
        CHECK(w.chunks() == 3);
        CHECK(w.bytes() == 4 + big.size());
        REQUIRE(w.close());
    }
    std::vector<uint8_t> raw = file_bytes(path);
    REQUIRE(raw.size() == kCaptureHeaderSize + 3 * kCaptureChunkHeaderSize + 4 + big.size());
    CHECK(std::string(reinterpret_cast<const char*>(raw.data()), 7) == "AXMOCAP");
    CHECK(raw[8] == 2);  // version, little-endian u16
    CHECK(raw[12] == 1); // UDP
    CHECK(std::string(reinterpret_cast<const char*>(raw.data() + 32), 4) == "CHNK");
    CHECK(raw[36] == 4); // chunk size
    CHECK(raw[54] == 0); // type: data
    CHECK(raw[64] == 0xff);
    CHECK(le32(raw, 32 + 24) == capture_crc32(raw.data() + 64, 4));
    CHECK(le32(raw, 32 + 28) == capture_crc32(raw.data() + 32, 28));

    CaptureReader r;
    std::string error;
    REQUIRE_MESSAGE(r.open(path, &error), error);
    CHECK(r.header().version == kCaptureVersion);
    CHECK(r.header().transport == CaptureTransport::Udp);
    CHECK(r.header().start_unix_ns > 0);
    CaptureChunk c;
    REQUIRE(r.next(c));
    CHECK(c.time_ns == 0); // relative to the first chunk
    CHECK(c.source_ipv4 == 0x7f000001);
    CHECK(c.source_port == 7004);
    CHECK(c.bytes == std::vector<uint8_t>{0xff, 0xdd, 1, 2});
    std::vector<uint8_t> joined;
    REQUIRE(r.next(c));
    CHECK(c.time_ns == 2500000);
    joined = c.bytes;
    REQUIRE(r.next(c));
    CHECK(c.source_port == 50000);
    joined.insert(joined.end(), c.bytes.begin(), c.bytes.end());
    CHECK(joined == big);
    CHECK_FALSE(r.next(c, &error));
    CHECK_FALSE(r.damage().any());
    REQUIRE(r.rewind());
    REQUIRE(r.next(c));
    CHECK(c.bytes.size() == 4);
    std::remove(path.c_str());
}

TEST_CASE("capture: not a capture, a future version and a truncated chunk are reported") {
    const std::string path = temp_path("b.axcap");
    CaptureReader r;
    std::string error;
    CHECK_FALSE(r.open(path + ".missing", &error));
    CHECK(error.find("cannot open") != std::string::npos);

    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fputs("\xff\xdd not a capture, a raw stream..........", f);
    std::fclose(f);
    CHECK_FALSE(r.open(path, &error));
    CHECK(error.find("not a capture") != std::string::npos);

    {
        CaptureWriter w;
        REQUIRE(w.open(path, CaptureTransport::Tcp));
        const uint8_t a[100] = {};
        REQUIRE(w.write(0, 0, 0, a, sizeof a));
        REQUIRE(w.write(5, 0, 0, a, sizeof a));
        REQUIRE(w.close());
    }
    std::vector<uint8_t> raw = file_bytes(path);
    raw.resize(raw.size() - 10);
    write_bytes(path, raw);
    REQUIRE(r.open(path, &error));
    CaptureChunk c;
    CHECK(r.next(c, &error));
    error.clear();
    CHECK_FALSE(r.next(c, &error));
    CHECK(error.empty()); // damage is counted, not an error
    CHECK(r.damage().truncated);
    CHECK(r.damage().chunks == 1);
    CHECK(r.damage().bytes_skipped == kCaptureChunkHeaderSize + 90);

    raw[8] = 9; // version 9
    write_bytes(path, raw);
    CHECK_FALSE(r.open(path, &error));
    CHECK(error.find("unsupported capture version 9") != std::string::npos);
    CHECK(is_capture(raw.data(), raw.size()));
    std::remove(path.c_str());
}

TEST_CASE("capture: any one flipped bit in a chunk costs at most that chunk") {
    const std::string path = temp_path("flip.axcap"), damaged = temp_path("flip_damaged.axcap");
    const int count = 12, victim = 5;
    write_numbered(path, count);
    const std::vector<uint8_t> clean = file_bytes(path);
    const size_t chunk_bytes = kCaptureChunkHeaderSize + 100;
    const size_t begin = kCaptureHeaderSize + victim * chunk_bytes;
    int checked = 0;
    // Every bit of the header and the first bytes of the payload of chunk 5.
    for (size_t at = begin; at < begin + kCaptureChunkHeaderSize + 8; ++at) {
        for (int bit = 0; bit < 8; ++bit) {
            std::vector<uint8_t> bytes = clean;
            bytes[at] ^= uint8_t(1 << bit);
            write_bytes(damaged, bytes);
            CaptureDamage damage;
            std::vector<int> got = read_numbered(damaged, &damage);
            INFO("byte " << at - begin << " bit " << bit);
            CHECK(got == all_but(count, victim));
            CHECK(damage.chunks == 1);
            CHECK(damage.bytes_skipped == chunk_bytes);
            ++checked;
        }
    }
    CHECK(checked == int(kCaptureChunkHeaderSize + 8) * 8);
    std::remove(path.c_str());
    std::remove(damaged.c_str());
}

TEST_CASE("capture: inserted garbage and a lost stretch resync on the next chunk") {
    const std::string path = temp_path("garbage.axcap");
    write_numbered(path, 8);
    std::vector<uint8_t> bytes = file_bytes(path);
    const size_t chunk_bytes = kCaptureChunkHeaderSize + 100;
    // Garbage (with a fake magic in it) before chunk 3, and half of chunk 6 cut out.
    const size_t cut = kCaptureHeaderSize + 6 * chunk_bytes + 10;
    bytes.erase(bytes.begin() + long(cut), bytes.begin() + long(cut + 60));
    std::vector<uint8_t> garbage = {'x', 'C', 'H', 'N', 'K', 1, 2, 3, 'C', 'H', 'N'};
    bytes.insert(bytes.begin() + long(kCaptureHeaderSize + 3 * chunk_bytes), garbage.begin(), garbage.end());
    write_bytes(path, bytes);
    CaptureDamage damage;
    std::vector<int> got = read_numbered(path, &damage);
    CHECK(got == std::vector<int>{0, 1, 2, 3, 4, 5, 7});
    CHECK(damage.chunks == 2);
    CHECK(damage.bytes_skipped == garbage.size() + chunk_bytes - 60);
    std::remove(path.c_str());
}

TEST_CASE("capture: version 1 files still read, and resync on the chunk magic") {
    const std::string path = temp_path("v1.axcap");
    std::vector<uint8_t> bytes(kCaptureHeaderSize, 0);
    std::memcpy(bytes.data(), kCaptureMagic, 8);
    bytes[8] = 1;
    bytes[10] = uint8_t(kCaptureHeaderSize);
    bytes[12] = 1;
    for (int i = 0; i < 4; ++i) {
        uint8_t h[kCaptureChunkHeaderSizeV1] = {'C', 'H', 'N', 'K', 100};
        h[8] = uint8_t(i * 10); // time
        h[16] = 1;              // sender 0x00000001
        h[20] = uint8_t(7 + i); // port
        bytes.insert(bytes.end(), h, h + sizeof h);
        bytes.insert(bytes.end(), 100, uint8_t(i));
        if (i == 1) {
            bytes.insert(bytes.end(), {'j', 'u', 'n', 'k'});
        }
    }
    write_bytes(path, bytes);
    CaptureReader r;
    std::string error;
    REQUIRE_MESSAGE(r.open(path, &error), error);
    CHECK(r.header().version == 1);
    CaptureChunk c;
    std::vector<int> got;
    while (r.next(c)) {
        CHECK(c.source_ipv4 == 1);
        CHECK(c.source_port == 7 + c.bytes[0]);
        CHECK(c.time_ns == 10 * c.bytes[0]);
        got.push_back(c.bytes[0]);
    }
    CHECK(got == std::vector<int>{0, 1, 2, 3});
    CHECK(r.damage().chunks == 1);
    CHECK(r.damage().bytes_skipped == 4);
    std::remove(path.c_str());
}

TEST_CASE("capture: connection boundaries are recorded and skipped unless asked for") {
    const std::string path = temp_path("boundary.axcap");
    {
        CaptureWriter w;
        REQUIRE(w.open(path, CaptureTransport::Tcp));
        const uint8_t a[3] = {1, 2, 3};
        REQUIRE(w.write_boundary(100));
        REQUIRE(w.write(200, 0, 0, a, 3));
        REQUIRE(w.write_boundary(300));
        REQUIRE(w.write(400, 0, 0, a, 3));
        REQUIRE(w.close());
    }
    CaptureReader r;
    REQUIRE(r.open(path));
    CaptureChunk c;
    int data = 0;
    while (r.next(c)) {
        CHECK_FALSE(c.boundary);
        ++data;
    }
    CHECK(data == 2);
    REQUIRE(r.open(path));
    r.set_report_boundaries(true);
    std::vector<std::string> seen;
    while (r.next(c)) {
        seen.push_back(c.boundary
                           ? "boundary " + std::to_string(c.source_ipv4) + ":" + std::to_string(c.source_port)
                           : "data " + std::to_string(c.bytes.size()));
        CHECK(c.bytes.size() == (c.boundary ? 0u : 3u));
    }
    CHECK(seen == std::vector<std::string>{"boundary 0:0", "data 3", "boundary 0:0", "data 3"});
    std::remove(path.c_str());
}

TEST_CASE("capture: a stream whose first bytes were already read loses nothing") {
    const std::string path = temp_path("stream.axcap");
    write_numbered(path, 5);
    std::FILE* f = std::fopen(path.c_str(), "rb");
    REQUIRE(f);
    uint8_t head[8];
    REQUIRE(std::fread(head, 1, 8, f) == 8);
    CaptureReader r;
    std::string error;
    REQUIRE_MESSAGE(r.open_stream(f, true, head, 8, "stream", &error), error);
    CaptureChunk c;
    int n = 0;
    while (r.next(c)) {
        CHECK(c.bytes == std::vector<uint8_t>(100, uint8_t(n)));
        ++n;
    }
    CHECK(n == 5);
    CHECK_FALSE(r.damage().any());
    std::remove(path.c_str());
}

TEST_CASE("capture: chunk times near 2^63 are clamped, so time arithmetic cannot overflow") {
    const std::string path = temp_path("time.axcap");
    {
        CaptureWriter w;
        REQUIRE(w.open(path, CaptureTransport::Tcp));
        const uint8_t a[1] = {7};
        REQUIRE(w.write(0, 0, 0, a, 1));
        REQUIRE(w.write(INT64_MAX, 0, 0, a, 1));
        REQUIRE(w.close());
    }
    CaptureReader r;
    REQUIRE(r.open(path));
    CaptureChunk c;
    REQUIRE(r.next(c));
    CHECK(c.time_ns == 0);
    REQUIRE(r.next(c));
    CHECK(c.time_ns == kCaptureMaxTimeNs);
    CHECK(c.time_ns + kCaptureMaxTimeNs > 0); // two of them still add up without overflow
    std::remove(path.c_str());
}

TEST_CASE("capture: a full disk is an error with the reason, and chunks reach the file within a second") {
    CaptureWriter full;
    std::string error;
    if (std::FILE* probe = std::fopen("/dev/full", "wb")) {
        std::fclose(probe);
        CHECK_FALSE(full.open("/dev/full", CaptureTransport::Tcp, &error));
        CHECK(error.find("No space left on device") != std::string::npos);
        CHECK(full.failed());
        CHECK_FALSE(full.write(0, 0, 0, reinterpret_cast<const uint8_t*>("x"), 1));
    } else {
        MESSAGE("SKIPPED: /dev/full is not available");
    }

    const std::string path = temp_path("flush.axcap");
    CaptureWriter w;
    REQUIRE(w.open(path, CaptureTransport::Tcp));
    CHECK(file_bytes(path).size() == kCaptureHeaderSize); // the header is on disk at once
    const uint8_t a[10] = {};
    const int64_t t0 = 5'000'000'000;
    REQUIRE(w.write(t0, 0, 0, a, sizeof a));
    REQUIRE(w.flush_if_due(t0 + kCaptureFlushIntervalNs / 2));
    CHECK(file_bytes(path).size() == kCaptureHeaderSize); // still buffered
    REQUIRE(w.flush_if_due(t0 + kCaptureFlushIntervalNs));
    CHECK(file_bytes(path).size() == kCaptureHeaderSize + kCaptureChunkHeaderSize + sizeof a);
    REQUIRE(w.close());
    std::remove(path.c_str());
}
