// SimCommands without sockets (issue 20, defects 8 and 11): a calibration Cancel cancels, the
// reply queue is bounded whatever arrives, and a take never overwrites a file: a reused name gets
// a fresh numbered file and its Result names it.
#include "core/base/clock.h"
#include "core/io/capture_file.h"
#include "core/remote/remote_command.h"
#include "core/sim/sim_commands.h"
#include "support/remote_replies.h"

#include <chrono>
#include <doctest/doctest.h>
#include <filesystem>
#include <thread>
#include <vector>

#ifndef _WIN32
#include <unistd.h>
#else
#include <process.h>
#define getpid _getpid
#endif

using namespace axis;
using axis::test::command;

namespace {

std::vector<RemoteReply> replies(SimCommands& sc, int64_t now) {
    std::vector<uint8_t> out;
    if (!sc.take(now, out)) {
        return {};
    }
    return test::parse_replies(out);
}

// Runs the commands' clock in real time until the Result of `index` arrives (the take writer
// answers from its own thread); keeps every reply.
RemoteReply wait_result(SimCommands& sc, uint32_t index, std::vector<RemoteReply>* all = nullptr) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < until) {
        for (const RemoteReply& r : replies(sc, monotonic_ns())) {
            if (all) {
                all->push_back(r);
            }
            if (r.type == RemoteReplyType::Result && r.index && *r.index == index) {
                return r;
            }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    FAIL("no Result for request " << index);
    return {};
}

std::string temp_dir() {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("axis_sim_commands_" + std::to_string(::getpid()));
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directories(dir, ec);
    REQUIRE_MESSAGE(!ec, ec.message());
    return dir.generic_string();
}

} // namespace

TEST_CASE(
    "sim commands: Cancel ends the running calibration with the Cancelled code, and nothing of it stays") {
    SimCommands sc;
    SimCommandsConfig cfg;
    cfg.step_ms = 1000;
    sc.configure(cfg, nullptr, CaptureTransport::Simulated);
    const int64_t t0 = 1'000'000'000;
    sc.handle(command(remote_command::kCalibrateMotion, 10, ",\"RunModel\":\"Auto\""), t0);
    std::vector<RemoteReply> got = replies(sc, t0);
    REQUIRE(got.size() == 2); // Response, PreparePoses
    CHECK(sc.queued_replies() == 15);
    sc.handle(command(remote_command::kCalibrateMotion, 11, ",\"Operation\":\"Cancel\""), t0 + 1);
    got = replies(sc, t0 + 1);
    REQUIRE(got.size() == 3);
    CHECK(got[0].type == RemoteReplyType::Response);
    CHECK(got[1].type == RemoteReplyType::Result);
    CHECK(*got[1].index == 10);
    CHECK(*got[1].code == int64_t(SimResult::Cancelled));
    CHECK(got[1].message == "cancelled");
    CHECK(*got[2].index == 11);
    CHECK(*got[2].code == 0);
    CHECK(sc.queued_replies() == 0);
    CHECK(replies(sc, t0 + 60'000'000'000).empty()); // no late progress of the cancelled one
    // Nothing to cancel now.
    sc.handle(command(remote_command::kCalibrateMotion, 12, ",\"Operation\":\"Cancel\""), t0 + 2);
    got = replies(sc, t0 + 2);
    REQUIRE(got.size() == 2);
    CHECK(*got[1].code == int64_t(SimResult::NothingToCancel));
    // A new calibration starts at once and runs to its Result 0.
    sc.handle(command(remote_command::kCalibrateMotion, 13), t0 + 3);
    got = replies(sc, t0 + 60'000'000'000);
    REQUIRE(got.size() == 17);
    CHECK(*got.back().index == 13);
    CHECK(*got.back().code == 0);
}

TEST_CASE("sim commands: the reply queue stays bounded whatever a client sends") {
    SimCommands sc;
    SimCommandsConfig cfg;
    cfg.step_ms = 60000; // every calibration message would wait a long time
    sc.configure(cfg, nullptr, CaptureTransport::Simulated);
    size_t most = 0;
    for (uint32_t i = 0; i < 100000; ++i) {
        sc.handle(command(remote_command::kCalibrateMotion, 2 * i + 1), 1000);
        sc.handle(command(remote_command::kCalibrateMotion, 2 * i + 2, ",\"Operation\":\"Cancel\""), 1000);
        most = std::max(most, sc.queued_replies());
    }
    MESSAGE("100000 Calibrate/Cancel pairs, never taken: at most " << most << " queued replies");
    CHECK(most <= SimCommands::kMaxQueuedReplies);
    CHECK(sc.overloaded() > 0); // counted, once the queue is full
    // Taking the replies makes room again.
    CHECK_FALSE(replies(sc, 1000).empty());
    const uint64_t overloaded = sc.overloaded();
    sc.handle(command(remote_command::kZeroPosition, 999999), 1000);
    CHECK(sc.overloaded() == overloaded);
}

TEST_CASE("sim commands: a reused take name gets a fresh numbered file, the Result names it, nothing is "
          "truncated") {
    const std::string dir = temp_dir();
    SimCommands sc;
    SimCommandsConfig cfg;
    cfg.take_dir = dir;
    sc.configure(cfg, nullptr, CaptureTransport::Tcp);
    std::vector<std::string> logged;
    sc.set_log([&](const std::string& line) { logged.push_back(line); });
    uint32_t index = 100;
    auto record = [&](const std::string& extra, int chunks, std::vector<RemoteReply>* all) {
        sc.handle(command(remote_command::kStartRecording, ++index, extra), monotonic_ns());
        RemoteReply started = wait_result(sc, index, all);
        REQUIRE(started.code);
        REQUIRE_MESSAGE(*started.code == 0, started.message);
        for (int i = 0; i < chunks; ++i) {
            const uint8_t b[4] = {uint8_t(i), 1, 2, 3};
            sc.on_stream(b, sizeof b, monotonic_ns());
        }
        sc.handle(command(remote_command::kStopRecording, ++index), monotonic_ns());
        RemoteReply stopped = wait_result(sc, index, all);
        REQUIRE_MESSAGE(*stopped.code == 0, stopped.message);
        CHECK(stopped.message == started.message);
        return started.message;
    };
    std::vector<RemoteReply> all;
    CHECK(record(",\"TakeName\":\"scene\"", 3, &all) == dir + "/scene.axcap");
    const auto first_size = std::filesystem::file_size(dir + "/scene.axcap");
    all.clear();
    CHECK(record(",\"TakeName\":\"scene\"", 7, &all) == dir + "/scene-2.axcap");
    CHECK(std::filesystem::file_size(dir + "/scene.axcap") == first_size);
    std::vector<std::string> notes;
    for (const RemoteReply& r : all) {
        if (r.type == RemoteReplyType::Notify) {
            notes.push_back(r.notify + " " + r.take_name);
        }
    }
    CHECK(notes == std::vector<std::string>{"RecordStarted scene-2", "RecordStoped scene-2",
                                            "RecordFinished scene-2"});
    // Default names go on counting past files that exist (an earlier run's take2 here).
    {
        CaptureWriter w;
        REQUIRE(w.open(dir + "/take2.axcap", CaptureTransport::Tcp));
    }
    CHECK(record("", 1, nullptr) == dir + "/take1.axcap");
    CHECK(record("", 1, nullptr) == dir + "/take3.axcap");
    CHECK(record("", 1, nullptr) == dir + "/take4.axcap");
    {
        // Closed before remove_all: Windows removes no open file.
        CaptureReader r;
        REQUIRE(r.open(dir + "/scene-2.axcap"));
        CaptureChunk c;
        int n = 0;
        while (r.next(c)) {
            ++n;
        }
        CHECK(n == 7);
    }
    REQUIRE(!logged.empty());
    CHECK(logged.back().find("take '" + dir + "/take4.axcap' finished: 1 chunks") == 0);
    // Start then Stop at once (one write of both): the Stop waits for the start, then finishes.
    sc.handle(command(remote_command::kStartRecording, ++index, ",\"TakeName\":\"quick\""), monotonic_ns());
    sc.handle(command(remote_command::kStopRecording, ++index), monotonic_ns());
    all.clear();
    RemoteReply stopped = wait_result(sc, index, &all);
    CHECK(*stopped.code == 0);
    CHECK(stopped.message == dir + "/quick.axcap");
    std::vector<std::string> order;
    for (const RemoteReply& x : all) {
        if (x.type != RemoteReplyType::Response) {
            order.push_back(x.type == RemoteReplyType::Notify ? x.notify : std::string(to_string(x.type)));
        }
    }
    CHECK(order ==
          std::vector<std::string>{"RecordStarted", "Result", "RecordStoped", "RecordFinished", "Result"});
    std::filesystem::remove_all(dir);
}
