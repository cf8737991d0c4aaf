// axis-mocap replay: a capture (or raw stream file) played back through the same framer, with
// its original timing or as fast as possible; out as JSON frames, raw bytes, or on the network.
#include "command.h"
#include "frame_json.h"
#include "net_cli.h"

#include "core/net/socket.h"
#include "core/sim/sim_server.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace axis::cli {

namespace {

int usage() {
    std::fprintf(
        stderr,
        "usage: axis-mocap replay FILE [--fast] [--speed X] [--json | --raw OUT|- | --tcp PORT | --udp "
        "HOST:PORT] [--loop] [--wait-clients N]\n"
        "  --json (default)  one JSON object per frame on stdout, like `decode`\n"
        "  --raw OUT         the recorded bytes, chunk by chunk (e.g. into `decode -`)\n"
        "  --tcp/--udp       serve it on the network like Axis Studio (original timing)\n");
    return 2;
}

void wait_for(std::chrono::steady_clock::time_point start, double at_s, double speed) {
    auto due = start + std::chrono::nanoseconds(int64_t(at_s / speed * 1e9));
    while (!interrupted() && std::chrono::steady_clock::now() < due) {
        auto left = due - std::chrono::steady_clock::now();
        std::this_thread::sleep_for(
            std::min<std::chrono::steady_clock::duration>(left, std::chrono::milliseconds(50)));
    }
}

int run_replay(int argc, char** argv) {
    std::string path, raw_out;
    bool fast = false, json = false, loop = false;
    double speed = 1;
    SimServerConfig net;
    net.tcp = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--fast") {
            fast = true;
        } else if (a == "--speed" && i + 1 < argc) {
            speed = std::atof(argv[++i]);
        } else if (a == "--json") {
            json = true;
        } else if (a == "--raw" && i + 1 < argc) {
            raw_out = argv[++i];
        } else if (a == "--wait-clients" && i + 1 < argc) {
            net.wait_for_clients = std::atoi(argv[++i]);
        } else if (a == "--loop") {
            loop = true;
        } else if (a == "--tcp" && i + 1 < argc) {
            net.tcp = true;
            net.tcp_port = uint16_t(std::atoi(argv[++i]));
        } else if (a == "--udp" && i + 1 < argc) {
            net.udp = true;
            if (!parse_host_port(argv[++i], net.udp_host, net.udp_port)) {
                return usage();
            }
        } else if (path.empty() && (a == "-" || a[0] != '-')) {
            path = a;
        } else {
            return usage();
        }
    }
    if (path.empty() || speed <= 0) {
        return usage();
    }
    install_interrupt_handler();

    if (net.tcp || net.udp) {
        net.sim.source = SimSource::Capture;
        net.sim.path = path;
        net.sim.loop = loop;
        SimServer server;
        std::string error;
        if (!server.start(net, &error)) {
            std::fprintf(stderr, "axis-mocap replay: %s\n", error.c_str());
            return 1;
        }
        if (net.tcp) {
            std::printf("serving tcp %s:%u\n", net.tcp_host.c_str(), unsigned(server.tcp_port()));
            std::fflush(stdout);
        }
        while (!interrupted() && server.running()) {
            server.wait_finished(50);
        }
        std::fprintf(stderr, "replay: %llu chunks, %llu bytes sent\n",
                     static_cast<unsigned long long>(server.batches_sent()),
                     static_cast<unsigned long long>(server.bytes_sent()));
        return 0;
    }

    FileFrameReader reader;
    std::string error;
    if (!reader.open(path, &error)) {
        std::fprintf(stderr, "axis-mocap replay: %s\n", error.c_str());
        return 1;
    }
    const auto start = std::chrono::steady_clock::now();
    if (!raw_out.empty()) {
        std::FILE* out = raw_out == "-" ? stdout : std::fopen(raw_out.c_str(), "wb");
        if (!out) {
            std::fprintf(stderr, "axis-mocap replay: cannot write '%s': %s\n", raw_out.c_str(),
                         std::strerror(errno));
            return 1;
        }
        CaptureChunk chunk;
        uint64_t bytes = 0, chunks = 0;
        while (!interrupted() && reader.next_chunk(chunk)) {
            if (!fast) {
                wait_for(start, double(chunk.time_ns) / 1e9, speed);
            }
            std::fwrite(chunk.bytes.data(), 1, chunk.bytes.size(), out);
            if (!fast) {
                std::fflush(out);
            }
            bytes += chunk.bytes.size();
            ++chunks;
        }
        if (out != stdout) {
            std::fclose(out);
        } else {
            std::fflush(out);
        }
        std::fprintf(stderr, "replay: %llu chunks, %llu bytes\n", static_cast<unsigned long long>(chunks),
                     static_cast<unsigned long long>(bytes));
        return 0;
    }
    (void)json; // JSON is the default output
    auto frame = std::make_unique<AnyFrame>();
    std::string line;
    double t = 0;
    uint64_t frames = 0;
    while (!interrupted() && reader.next(*frame, t)) {
        if (!fast) {
            wait_for(start, t, speed);
        }
        line.clear();
        append_frame_json(*frame, line);
        line += '\n';
        std::fwrite(line.data(), 1, line.size(), stdout);
        if (!fast) {
            std::fflush(stdout);
        }
        ++frames;
    }
    std::fflush(stdout);
    const FramerStats& s = reader.stats();
    std::fprintf(stderr,
                 "replay: %llu frames, %llu bytes, %llu resyncs, %llu bytes skipped, %llu undecodable\n",
                 static_cast<unsigned long long>(frames), static_cast<unsigned long long>(s.bytes),
                 static_cast<unsigned long long>(s.resyncs), static_cast<unsigned long long>(s.bytes_skipped),
                 static_cast<unsigned long long>(reader.undecodable()));
    return 0;
}

} // namespace

AXIS_CLI_COMMAND(
    replay, "replay",
    "replay FILE [--fast] [--json | --raw OUT | --tcp PORT | --udp HOST:PORT]   play a capture back",
    run_replay);

} // namespace axis::cli
