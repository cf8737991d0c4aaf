// AsyncCaptureWriter: a capture written off the caller's thread, bounded, never blocking the
// caller, and abandoned in bounded time when the disk blocks (issue 20, defect 9). Real files and
// real FIFOs whose reader never reads.
#include "core/net/async_capture_writer.h"

#include <chrono>
#include <cstdio>
#include <doctest/doctest.h>
#include <filesystem>
#include <thread>
#include <vector>

#ifndef _WIN32
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

using namespace axis;

namespace {

std::string temp_dir(const char* name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("axis_async_capture_" + std::to_string(::getpid()) + "_" + name);
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directories(dir, ec);
    REQUIRE_MESSAGE(!ec, ec.message());
    return dir.generic_string();
}

std::vector<int> chunk_numbers(const std::string& path) {
    CaptureReader r;
    std::string error;
    REQUIRE_MESSAGE(r.open(path, &error), error);
    std::vector<int> got;
    CaptureChunk c;
    while (r.next(c)) {
        got.push_back(c.bytes.empty() ? -1 : c.bytes[0]);
    }
    return got;
}

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

bool wait_for(const std::function<bool()>& done, int ms) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (!done()) {
        if (std::chrono::steady_clock::now() > until) {
            return false;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
}

} // namespace

TEST_CASE("async capture: every chunk pushed reaches the file, in order, and the status counts them") {
    const std::string dir = temp_dir("order");
    AsyncCaptureWriter w;
    std::string error;
    REQUIRE(w.start([&](uint32_t) { return dir + "/a.axcap"; }, 1, CaptureTransport::Tcp, CaptureCreate::New,
                    &error));
    for (int i = 0; i < 500; ++i) {
        std::vector<uint8_t> payload(300, uint8_t(i));
        REQUIRE(w.push(int64_t(i) * 1000000, payload.data(), payload.size()));
    }
    CHECK(w.active());
    REQUIRE(w.finish_within(1000, 10000));
    const AsyncCaptureWriter::Status st = w.status();
    CHECK(st.state == AsyncCaptureWriter::State::Finished);
    CHECK(st.ok());
    CHECK(st.chunks == 500);
    CHECK(st.bytes == 500 * 300);
    CHECK(st.path == dir + "/a.axcap");
    std::vector<int> want;
    for (int i = 0; i < 500; ++i) {
        want.push_back(uint8_t(i));
    }
    CHECK(chunk_numbers(dir + "/a.axcap") == want);
    // Nothing is accepted after the end.
    uint8_t b = 1;
    CHECK_FALSE(w.push(0, &b, 1));
}

TEST_CASE("async capture: CaptureCreate::New never opens a path that exists, of any kind") {
    const std::string dir = temp_dir("new");
    {
        CaptureWriter w;
        REQUIRE(w.open(dir + "/taken.axcap", CaptureTransport::Tcp));
        uint8_t b[3] = {7, 7, 7};
        REQUIRE(w.write(0, 0, 0, b, 3));
        REQUIRE(w.close());
    }
    const std::vector<int> kept = chunk_numbers(dir + "/taken.axcap");
    CaptureWriter w;
    std::string error;
    CHECK_FALSE(w.open(dir + "/taken.axcap", CaptureTransport::Tcp, &error, CaptureCreate::New));
    CHECK(w.exists());
    CHECK(error.find("exists") != std::string::npos);
    CHECK(chunk_numbers(dir + "/taken.axcap") == kept);
    // A missing folder is an error of its own, not "exists".
    CHECK_FALSE(w.open(dir + "/no/such.axcap", CaptureTransport::Tcp, &error, CaptureCreate::New));
    CHECK_FALSE(w.exists());

    // The writer thread goes on to the next name; the status says which attempt it opened.
    AsyncCaptureWriter a;
    auto name = [&](uint32_t k) {
        return dir + (k == 0 ? "/taken.axcap" : "/taken-" + std::to_string(k + 1) + ".axcap");
    };
    REQUIRE(a.start(name, 10, CaptureTransport::Tcp, CaptureCreate::New));
    REQUIRE(a.finish_within(1000, 10000));
    CHECK(a.status().path == dir + "/taken-2.axcap");
    CHECK(a.status().attempt == 1);
    CHECK(chunk_numbers(dir + "/taken.axcap") == kept);
    // Every name in use: a clear error, nothing overwritten.
    a.reset();
    REQUIRE(a.start([&](uint32_t k) { return name(k % 2); }, 4, CaptureTransport::Tcp, CaptureCreate::New));
    REQUIRE(wait_for([&] { return !a.active(); }, 5000));
    CHECK(a.status().path.empty());
    CHECK(a.status().error.find("exists") != std::string::npos);
#ifndef _WIN32
    // A symlink (to a file elsewhere) and a FIFO are never opened either.
    const std::string outside = dir + "/outside.txt";
    std::FILE* f = std::fopen(outside.c_str(), "wb");
    REQUIRE(f);
    std::fputs("keep", f);
    std::fclose(f);
    REQUIRE(::symlink(outside.c_str(), (dir + "/link.axcap").c_str()) == 0);
    REQUIRE(::mkfifo((dir + "/fifo.axcap").c_str(), 0600) == 0);
    for (const char* p : {"/link.axcap", "/fifo.axcap"}) {
        const auto t0 = std::chrono::steady_clock::now();
        CHECK_FALSE(w.open(dir + p, CaptureTransport::Tcp, &error, CaptureCreate::New));
        CHECK(w.exists());
        CHECK(ms_since(t0) < 1000); // the FIFO was not opened (that would block: no reader)
    }
    CHECK(std::filesystem::file_size(outside) == 4);
#endif
}

#ifndef _WIN32
TEST_CASE(
    "async capture: a writer blocked opening a FIFO costs the producer nothing and is abandoned in bounded "
    "time") {
    const std::string dir = temp_dir("fifo_open");
    const std::string fifo = dir + "/blocked.fifo";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    AsyncCaptureWriter w;
    // Replace opens what is there, as `record -o FIFO` does: no reader, so open() blocks.
    REQUIRE(w.start([&](uint32_t) { return fifo; }, 1, CaptureTransport::Tcp, CaptureCreate::Replace, nullptr,
                    64));
    std::vector<uint8_t> payload(1400, 1);
    const auto t0 = std::chrono::steady_clock::now();
    int accepted = 0;
    for (int i = 0; i < 1000; ++i) {
        accepted += w.push(i, payload.data(), payload.size()) ? 1 : 0;
    }
    const double push_ms = ms_since(t0);
    MESSAGE("1000 pushes while the writer is blocked: " << push_ms << " ms, " << accepted << " queued");
    CHECK(push_ms < 1000);
    CHECK(accepted > 0);
    CHECK(accepted < 1000); // the bound holds...
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    AsyncCaptureWriter::Status st = w.status();
    CHECK(st.state == AsyncCaptureWriter::State::Opening);
    CHECK(st.lost == uint64_t(1000 - accepted)); // ...and what it refused is counted
    const auto t1 = std::chrono::steady_clock::now();
    CHECK_FALSE(w.finish_within(100, 300));
    const double finish_ms = ms_since(t1);
    MESSAGE("finish_within(100, 300) of a blocked writer returned after " << finish_ms << " ms");
    CHECK(finish_ms < 1000);
    CHECK(w.status().state == AsyncCaptureWriter::State::Abandoned);
    CHECK(w.blocked());
    // One writer thread at most: a new start is refused while the abandoned one is blocked.
    std::string error;
    CHECK_FALSE(w.start([&](uint32_t) { return dir + "/next.axcap"; }, 1, CaptureTransport::Tcp,
                        CaptureCreate::New, &error));
    CHECK(error.find("blocked on '" + fifo + "'") != std::string::npos);
    // Unblock it: the abandoned thread ends on its own, then a new start works.
    const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    REQUIRE(reader >= 0);
    CHECK(wait_for([&] { return !w.blocked(); }, 5000));
    ::close(reader);
    REQUIRE(
        w.start([&](uint32_t) { return dir + "/next.axcap"; }, 1, CaptureTransport::Tcp, CaptureCreate::New));
    REQUIRE(w.finish_within(1000, 10000));
    CHECK(w.status().ok());
}

TEST_CASE("async capture: a FIFO whose reader stops reading blocks only the writer thread; loss is counted") {
    const std::string dir = temp_dir("fifo_write");
    const std::string fifo = dir + "/stalled.fifo";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK); // opens, never reads
    REQUIRE(reader >= 0);
    AsyncCaptureWriter w;
    {
        REQUIRE(w.start([&](uint32_t) { return fifo; }, 1, CaptureTransport::Tcp, CaptureCreate::Replace,
                        nullptr, 256));
        REQUIRE(wait_for([&] { return w.status().state == AsyncCaptureWriter::State::Open; }, 5000));
        std::vector<uint8_t> payload(1400, 2);
        double worst_ms = 0;
        for (int i = 0; i < 2000; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            w.push(i, payload.data(), payload.size());
            worst_ms = std::max(worst_ms, ms_since(t0));
            if (i % 100 == 0) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
        }
        const AsyncCaptureWriter::Status st = w.status();
        MESSAGE("2000 pushes of 1400 bytes into a FIFO nobody reads: slowest push "
                << worst_ms << " ms, " << st.chunks << " written, " << st.lost << " lost");
        CHECK(worst_ms < 200);
        CHECK(st.lost > 0);
        CHECK_FALSE(st.ok());
        CHECK(st.chunks + st.lost + st.queued <= 2000);
        const auto t1 = std::chrono::steady_clock::now();
        CHECK_FALSE(w.finish_within(100, 500));
        CHECK(ms_since(t1) < 1500);
        CHECK(w.blocked());
    }
    // Reading unblocks the abandoned thread: it stops at once and closes (the reader stays open
    // until then, so its write never meets a closed pipe).
    std::vector<uint8_t> sink(1 << 16);
    CHECK(wait_for(
        [&] {
            while (::read(reader, sink.data(), sink.size()) > 0) {
            }
            return !w.blocked();
        },
        5000));
    ::close(reader);
}
#endif
