// Remote control end to end on 127.0.0.1: a Receiver sends commands up its TCP connection to
// the simulator server, which answers like Axis Studio; also over the in-process simulator.
// Round-trip times are printed (never asserted).
#include "core/io/capture_file.h"
#include "core/net/socket.h"
#include "core/protocol/encoder.h"
#include "core/remote/remote_message.h"
#include "core/sim/sim_server.h"
#include "core/sim/simulated_source.h"
#include "net/net_test_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <doctest/doctest.h>
#include <filesystem>
#include <unistd.h>

using namespace axis;
using namespace axis::test;

namespace {

RemoteRequest command(std::string_view name) {
    RemoteRequest r;
    r.command = std::string(name);
    return r;
}

// Events of request `id` (and every Notify) until its final stage, or timeout.
std::vector<RemoteEvent> wait_final(Receiver& rx, uint32_t id, std::vector<RemoteEvent>* notifies = nullptr,
                                    int timeout_ms = 10000) {
    std::vector<RemoteEvent> got;
    wait_until(
        [&] {
            RemoteEvent ev;
            while (rx.poll_command_event(ev)) {
                if (ev.stage == RemoteStage::Notify) {
                    if (notifies) {
                        notifies->push_back(ev);
                    }
                } else if (ev.id == id) {
                    got.push_back(ev);
                }
            }
            return !got.empty() &&
                   (got.back().stage == RemoteStage::Result || got.back().stage == RemoteStage::NoReply ||
                    got.back().stage == RemoteStage::SendFailed);
        },
        timeout_ms);
    return got;
}

struct Served {
    SimServer server;
    Receiver rx;
    bool start(SimCommandsConfig commands, int timeout_ms = 3000) {
        SimServerConfig cfg;
        cfg.tcp_port = 0;
        cfg.sim.rate_hz = 60;
        cfg.sim.commands = commands;
        std::string error;
        if (!server.start(cfg, &error)) {
            MESSAGE(error);
            return false;
        }
        ReceiverConfig rc;
        rc.port = server.tcp_port();
        rc.command_timeout_ms = timeout_ms;
        if (!rx.start(rc, &error)) {
            MESSAGE(error);
            return false;
        }
        return wait_until([&] { return rx.connected(); }, 5000);
    }
};

std::string temp_dir() {
    // std::filesystem, not a shell: the same test runs as unit_tests.exe under Wine.
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("axis_remote_test_" + std::to_string(::getpid()));
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    REQUIRE_MESSAGE(!ec, ec.message());
    return dir.generic_string();
}

void print_rtt(const char* what, std::vector<double> ms) {
    std::sort(ms.begin(), ms.end());
    std::printf("remote control round trip (%s, %zu requests): median %.3f ms, min %.3f ms, max %.3f ms\n",
                what, ms.size(), ms[ms.size() / 2], ms.front(), ms.back());
}

} // namespace

TEST_CASE(
    "remote loopback: ZeroPosition over TCP gets Response then Result 0 and brings the hips to the origin") {
    Served s;
    REQUIRE(s.start({}));
    BvhFrame f;
    REQUIRE(wait_until([&] { return s.rx.latest_bvh(0, f); }, 5000));
    // The procedural walk goes round a circle, away from the origin most of the time.
    REQUIRE(wait_until(
        [&] { return s.rx.latest_bvh(0, f) && std::hypot(f.position(0).x, f.position(0).z) > 20.0f; },
        10000));
    std::vector<double> rtt;
    uint32_t id = 0;
    for (int i = 0; i < 20; ++i) {
        id = s.rx.send_command(command(remote_command::kZeroPosition));
        auto ev = wait_final(s.rx, id);
        REQUIRE(ev.size() == 2);
        CHECK(ev[0].stage == RemoteStage::Response);
        CHECK(ev[1].stage == RemoteStage::Result);
        CHECK(ev[1].code == 0);
        CHECK(ev[1].command == "ZeroPosition");
        rtt.push_back(ev[1].elapsed_ms);
    }
    print_rtt("TCP, ZeroPosition to Result", rtt);
    // Frames after the Result start at the origin and walk on from there.
    FrameInfo info;
    REQUIRE(s.rx.latest_bvh(0, f, &info));
    const uint32_t after = f.frame_index + 2;
    REQUIRE(wait_until([&] { return s.rx.latest_bvh(0, f) && f.frame_index >= after; }, 5000));
    CHECK(std::hypot(f.position(0).x, f.position(0).z) < 10.0f);
    const RemoteStats st = s.rx.command_stats();
    CHECK(st.requests == 20);
    CHECK(st.replies == 40);
    CHECK(st.malformed + st.unknown + st.unmatched == 0);
    CHECK(s.rx.stats().avatars_dropped == 0);
}

TEST_CASE("remote loopback: calibration runs PreparePoses, countdowns, collection, then a Result") {
    SimCommandsConfig c;
    c.step_ms = 5;
    Served s;
    REQUIRE(s.start(c));
    RemoteRequest r = command(remote_command::kCalibrateMotion);
    r.params = {{"RunModel", "Auto"}};
    uint32_t id = s.rx.send_command(r);
    auto ev = wait_final(s.rx, id);
    REQUIRE(ev.size() >= 3);
    CHECK(ev.front().stage == RemoteStage::Response);
    CHECK(ev.back().stage == RemoteStage::Result);
    CHECK(ev.back().code == 0);
    int countdowns = 0, collects = 0, last_progress = -1;
    REQUIRE(ev[1].extra_type == "PreparePoses");
    REQUIRE(ev[1].poses.size() == 2);
    for (size_t i = 2; i + 1 < ev.size(); ++i) {
        CHECK(ev[i].stage == RemoteStage::Progress);
        CHECK(ev[i].poses == ev[1].poses);
        if (ev[i].extra_type == "PreparePose") {
            ++countdowns;
            CHECK(ev[i].value >= 1);
            last_progress = -1;
        } else if (ev[i].extra_type == "PoseCollect") {
            ++collects;
            CHECK(ev[i].value > last_progress);
            last_progress = int(ev[i].value);
        }
    }
    CHECK(countdowns == 6);
    CHECK(collects == 8);
    CHECK(last_progress == 100);
}

TEST_CASE("remote loopback: recording a take writes a capture and sends the notifications") {
    SimCommandsConfig c;
    c.take_dir = temp_dir();
    Served s;
    REQUIRE(s.start(c));
    RemoteRequest start = command(remote_command::kStartRecording);
    start.params = {{"TakeName", "take_one"}};
    std::vector<RemoteEvent> notes;
    auto ev = wait_final(s.rx, s.rx.send_command(start), &notes);
    REQUIRE(!ev.empty());
    CHECK(ev.back().code == 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    // A second start while recording is refused with a non-zero code.
    ev = wait_final(s.rx, s.rx.send_command(start), &notes);
    CHECK(ev.back().code != 0);
    ev = wait_final(s.rx, s.rx.send_command(command(remote_command::kStopRecording)), &notes);
    CHECK(ev.back().code == 0);
    REQUIRE(wait_until(
        [&] {
            RemoteEvent e;
            while (s.rx.poll_command_event(e)) {
                notes.push_back(e);
            }
            return notes.size() >= 3;
        },
        5000));
    REQUIRE(notes.size() == 3);
    CHECK(notes[0].notify == "RecordStarted");
    CHECK(notes[1].notify == "RecordStoped");
    CHECK(notes[2].notify == "RecordFinished");
    CHECK(notes[2].take_name == "take_one");
    CHECK(notes[2].take_dir == c.take_dir);
    const std::string path = c.take_dir + "/take_one." + notes[2].suffix;
    CaptureReader reader;
    std::string error;
    REQUIRE_MESSAGE(reader.open(path, &error), error);
    CaptureChunk chunk;
    Framer framer;
    int frames = 0;
    while (reader.next(chunk)) {
        framer.feed(chunk.bytes.data(), chunk.bytes.size());
        RawFrame raw;
        while (framer.next(raw)) {
            ++frames;
        }
    }
    CHECK(frames >= 5); // 200 ms at 60 Hz
    // A take name that would leave the folder is refused.
    start.params = {{"TakeName", "../escape"}};
    ev = wait_final(s.rx, s.rx.send_command(start));
    CHECK(ev.back().code != 0);
    std::remove(path.c_str());
}

TEST_CASE("remote loopback: a refusing simulator gives a non-zero code, a silent one times out") {
    SimCommandsConfig refuse;
    refuse.mode = SimCommandMode::Refuse;
    refuse.refuse_code = 42;
    {
        Served s;
        REQUIRE(s.start(refuse));
        auto ev = wait_final(s.rx, s.rx.send_command(command(remote_command::kStartCapture)));
        REQUIRE(ev.size() == 2);
        CHECK(ev[1].code == 42);
        CHECK(!ev[1].message.empty());
    }
    SimCommandsConfig silent;
    silent.mode = SimCommandMode::Silent;
    Served s;
    REQUIRE(s.start(silent, 150));
    auto ev = wait_final(s.rx, s.rx.send_command(command(remote_command::kZeroPosition)));
    REQUIRE(ev.size() == 1);
    CHECK(ev[0].stage == RemoteStage::NoReply);
    CHECK(ev[0].elapsed_ms >= 150.0);
    CHECK(s.rx.command_stats().timeouts == 1);
    // Frames kept flowing all the while.
    BvhFrame f;
    CHECK(s.rx.latest_bvh(0, f));
}

TEST_CASE("remote loopback: without a connection a command fails at once, and a stopped receiver too") {
    // A port nobody listens on.
    Socket probe;
    REQUIRE(probe.open(Socket::Type::Tcp));
    REQUIRE(probe.bind({0x7f000001, 0}));
    const uint16_t port = probe.local_endpoint().port;
    probe.close();
    Receiver rx;
    ReceiverConfig rc;
    rc.port = port;
    REQUIRE(rx.start(rc));
    // Wait for the first refused connect so the receiver is idle, not connecting.
    REQUIRE(wait_until(
        [&] {
            ReceiverEvent e;
            while (rx.poll_event(e)) {
                if (e.type == ReceiverEventType::Error) {
                    return true;
                }
            }
            return false;
        },
        5000));
    auto ev = wait_final(rx, rx.send_command(command(remote_command::kZeroPosition)));
    REQUIRE(!ev.empty());
    CHECK(ev.back().stage != RemoteStage::Result); // SendFailed, or NoReply if a retry was connecting
    rx.stop();
    ev = wait_final(rx, rx.send_command(command(remote_command::kZeroPosition)));
    REQUIRE(ev.size() == 1);
    CHECK(ev[0].stage == RemoteStage::SendFailed);
}

TEST_CASE(
    "remote loopback: a server sending odd replies, a huge N and garbage around frames loses no frame") {
    Socket listener;
    REQUIRE(listener.open(Socket::Type::Tcp));
    REQUIRE(listener.bind({0x7f000001, 0}));
    REQUIRE(listener.listen(1));
    Receiver rx;
    ReceiverConfig rc;
    rc.port = listener.local_endpoint().port;
    rc.command_timeout_ms = 5000;
    REQUIRE(rx.start(rc));
    Socket client;
    REQUIRE(wait_until(
        [&] {
            client = listener.accept();
            return client.valid();
        },
        5000));
    uint32_t id = rx.send_command(command(remote_command::kZeroPosition));
    // Read the request the receiver sent and check it is the documented shape.
    RemoteMessageReader reader;
    std::string request;
    REQUIRE(wait_until(
        [&] {
            uint8_t buf[512];
            long n = client.recv(buf, sizeof buf);
            if (n > 0) {
                reader.feed(buf, size_t(n));
                std::string_view json;
                if (reader.next(json)) {
                    request = std::string(json);
                }
            }
            return !request.empty();
        },
        5000));
    CHECK(request.find("\"Command\":\"ZeroPosition\"") != std::string::npos);
    CHECK(request.find("\"Index\":" + std::to_string(id)) != std::string::npos);
    CHECK(request.find("\"Type\":\"Command\"") != std::string::npos);
    std::vector<uint8_t> stream;
    auto frame = [&](uint32_t index) {
        BvhFrame f;
        f.version = kVersionAxisStudio;
        f.with_disp = true;
        f.data_count = 354;
        f.avatar_name.assign("chr00");
        f.frame_index = index;
        encode_bvh(f, stream);
    };
    auto msg = [&](const std::string& json) { encode_remote_message(json, stream); };
    const std::string idx = std::to_string(id);
    frame(1);
    msg("{\"Type\":\"Response\",\"Command\":\"ZeroPosition\",\"Index\":" + idx + "}");
    msg("not json at all");
    msg("{\"Type\":\"Whatever\",\"Index\":" + idx + "}");
    msg("{\"Type\":\"Result\",\"Command\":\"StartCapture\",\"Index\":" + idx + ",\"Code\":0}");
    frame(2);
    const uint8_t huge[] = {0xdf, 0xd4, 0x4a, 0x00, 0xff, 0xff, 0xff, 0xff, 0x01, 0x02};
    stream.insert(stream.end(), huge, huge + sizeof huge);
    frame(3);
    msg("{\"Type\":\"Result\",\"Command\":\"ZeroPosition\",\"Index\":" + idx +
        ",\"Code\":0,\"Message\":\"ok\"}");
    frame(4);
    size_t sent = 0;
    REQUIRE(wait_until(
        [&] {
            long n = client.send(stream.data() + sent, std::min<size_t>(37, stream.size() - sent));
            if (n > 0) {
                sent += size_t(n);
            }
            return sent == stream.size();
        },
        5000));
    auto ev = wait_final(rx, id);
    REQUIRE(ev.size() == 2);
    CHECK(ev[1].message == "ok");
    BvhFrame f;
    REQUIRE(wait_until([&] { return rx.latest_bvh(0, f) && f.frame_index == 4; }, 5000));
    CHECK(rx.stats().frames == 4);
    const RemoteStats st = rx.command_stats();
    CHECK(st.malformed == 1);
    CHECK(st.unknown == 1);
    CHECK(st.unmatched == 1);
}

TEST_CASE("remote loopback: the in-process simulator answers too (no socket)") {
    Receiver rx;
    ReceiverConfig rc;
    rc.transport = Transport::Simulated;
    SimulatorConfig sim;
    sim.commands.step_ms = 2;
    rc.source = simulated_source(sim);
    REQUIRE(rx.start(rc));
    std::vector<double> rtt;
    for (int i = 0; i < 20; ++i) {
        auto ev = wait_final(rx, rx.send_command(command(remote_command::kZeroPosition)));
        REQUIRE(ev.size() == 2);
        CHECK(ev[1].code == 0);
        rtt.push_back(ev[1].elapsed_ms);
    }
    print_rtt("in-process simulator, ZeroPosition to Result", rtt);
    auto ev = wait_final(rx, rx.send_command(command(remote_command::kCalibrateMotion)));
    CHECK(ev.size() == 2 + 1 + 14);
    CHECK(ev.back().code == 0);
}
