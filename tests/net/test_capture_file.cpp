#include "core/io/capture_file.h"

#include <cstdio>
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
} // namespace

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
    CHECK(raw[8] == 1);  // version, little-endian u16
    CHECK(raw[12] == 1); // UDP
    CHECK(std::string(reinterpret_cast<const char*>(raw.data() + 32), 4) == "CHNK");
    CHECK(raw[36] == 4); // chunk size
    CHECK(raw[56] == 0xff);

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
    CHECK(error.find("cannot read") != std::string::npos);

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
        REQUIRE(w.close());
    }
    std::vector<uint8_t> raw = file_bytes(path);
    raw.resize(raw.size() - 10);
    f = std::fopen(path.c_str(), "wb");
    std::fwrite(raw.data(), 1, raw.size(), f);
    std::fclose(f);
    REQUIRE(r.open(path, &error));
    CaptureChunk c;
    CHECK_FALSE(r.next(c, &error));
    CHECK(error == "truncated chunk");

    raw[8] = 9; // version 9
    f = std::fopen(path.c_str(), "wb");
    std::fwrite(raw.data(), 1, raw.size(), f);
    std::fclose(f);
    CHECK_FALSE(r.open(path, &error));
    CHECK(error.find("unsupported capture version 9") != std::string::npos);
    CHECK(is_capture(raw.data(), raw.size()));
    std::remove(path.c_str());
}
