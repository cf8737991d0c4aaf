// axis-mocap replay: a capture (or raw stream file) played back through the same framer, with
// its original timing or as fast as possible; out as JSON frames, raw bytes, or on the network.
#include "command.h"
#include "frame_json.h"
#include "net_cli.h"
#include "output_file.h"
#include "progress.h"

#include "core/net/socket.h"
#include "core/sim/sim_server.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

namespace axis::cli {

namespace {

// The slowest and fastest --speed: slower would wait for years, faster is --fast.
constexpr double kMinSpeed = 1e-3, kMaxSpeed = 1e6;

// Until `due_ns` after `start` (a CapturePiece's due time), or an interrupt.
void wait_for(std::chrono::steady_clock::time_point start, int64_t due_ns) {
    const auto due = start + std::chrono::nanoseconds(due_ns);
    while (!interrupted() && std::chrono::steady_clock::now() < due) {
        auto left = due - std::chrono::steady_clock::now();
        std::this_thread::sleep_for(
            std::min<std::chrono::steady_clock::duration>(left, std::chrono::milliseconds(50)));
    }
}

// Exit status after a playback: a read error, else damage (kExitDamaged), else fine.
int playback_status(const CaptureSourceStats& stats, const std::string& path) {
    if (stats.read_failed) {
        print_error("replay", "error reading '" + path + "': " + stats.error);
        return kExitError;
    }
    return stats.damage.any() ? kExitDamaged : kExitOk;
}

int output_failed(const char* what) {
    print_error("replay", std::string("cannot write ") + what + ": " + std::strerror(errno));
    return kExitError;
}

int run_replay(int argc, char** argv) {
    std::string path, raw_out;
    bool fast = false, json = false, loop = false, no_wait = false, force = false;
    double speed = 1, progress_s = 5;
    uint64_t max_frames = 0;
    SimServerConfig net;
    net.tcp = false;
    net.wait_for_clients = 1;
    ArgParser args(
        "replay", "FILE [--fast | --speed X] [--json | --raw OUT | --tcp PORT | --udp HOST:PORT] [options]",
        "Plays a capture (or a raw stream file) back through the same framer as the live receiver,\n"
        "with its original timing unless --fast. FILE may be - for stdin.");
    args.single_positional("FILE", "the capture or raw stream (- for stdin)", path);
    args.flag("--fast", "as fast as possible instead of the original timing", fast);
    args.number("--speed", "X", "timing scale: 2 = twice as fast (0.001..1000000; default 1)", kMinSpeed,
                kMaxSpeed, speed);
    args.flag("--json", "one JSON object per frame on stdout, like decode (the default)", json);
    args.text("--raw", "OUT", "the recorded bytes, chunk by chunk, into OUT (- for stdout)", raw_out);
    args.flag("--force", "--raw: overwrite OUT if it exists (never FILE itself)", force);
    args.port("--tcp", "serve it on this TCP port like Axis Studio (0: any free port)", net.tcp_port, true);
    add_udp_destination(args, "send it as UDP datagrams to HOST:PORT", net.udp_host, net.udp_port, net.udp);
    args.text("--host", "ADDR", "--tcp: the address to listen on (default 127.0.0.1)", net.tcp_host);
    args.integer("--wait-clients", "N", "--tcp: start once N clients are connected (default 1)", 1, 16,
                 net.wait_for_clients);
    args.flag("--no-wait", "--tcp: start at once, without waiting for a client", no_wait);
    args.flag("--loop", "--tcp/--udp: start over at the end", loop);
    add_frames_option(args, max_frames, "--json: stop after N frames");
    add_progress_option(args, progress_s);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    net.tcp = args.given("--tcp");
    if (path.empty()) {
        return args.usage_error("FILE is required");
    }
    if (int(json) + int(!raw_out.empty()) + int(net.tcp || net.udp) > 1) {
        return args.usage_error("choose one of --json, --raw, --tcp/--udp");
    }
    if (fast && args.given("--speed")) {
        return args.usage_error("--fast and --speed exclude each other");
    }
    if (std::string why; !raw_out.empty() && !output_allowed(raw_out, force, {path}, why)) {
        print_error("replay", why);
        return kExitError;
    }
    install_interrupt_handler();
    CapturePlayback playback;
    playback.fast = fast;
    playback.speed = speed;

    if (net.tcp || net.udp) {
        net.sim.source = SimSource::Capture;
        net.sim.path = path;
        net.sim.loop = loop;
        net.sim.capture_fast = fast;
        net.sim.capture_speed = speed;
        net.hold_slow_clients = true; // a replay waits for its clients rather than dropping them
        if (no_wait || !net.tcp) {
            net.wait_for_clients = 0;
        }
        SimServer server;
        std::string error;
        if (!server.start(net, &error)) {
            print_error("replay", error);
            return kExitError;
        }
        if (net.tcp) {
            std::printf("serving tcp %s:%u\n", net.tcp_host.c_str(), unsigned(server.tcp_port()));
            std::fflush(stdout);
            if (net.wait_for_clients > 0) {
                std::fprintf(stderr,
                             "replay: waiting for %d client(s) on tcp port %u (--no-wait starts at once)\n",
                             net.wait_for_clients, unsigned(server.tcp_port()));
            }
        }
        Progress progress(progress_s);
        while (!interrupted() && server.running()) {
            server.wait_finished(50);
            if (progress.due()) {
                std::fprintf(stderr, "replay: %.0f s, %llu chunks, %llu bytes sent, %d client(s)\n",
                             progress.elapsed_s(), static_cast<unsigned long long>(server.batches_sent()),
                             static_cast<unsigned long long>(server.bytes_sent()), server.clients());
            }
        }
        server.stop();
        const CaptureSourceStats stats = server.capture_stats();
        std::fprintf(stderr, "replay: %llu chunks, %llu bytes sent, paced over %.3f s%s\n",
                     static_cast<unsigned long long>(server.batches_sent()),
                     static_cast<unsigned long long>(server.bytes_sent()), double(server.last_due_ns()) / 1e9,
                     damage_summary(stats).c_str());
        if (server.bytes_sent() == 0) {
            std::fprintf(stderr,
                         "replay: warning: nothing was sent (an empty capture, or no client connected)\n");
        }
        return playback_status(stats, path);
    }

    FileFrameReader reader;
    std::string error;
    if (!reader.open(path, &error)) {
        print_error("replay", error);
        return kExitError;
    }
    reader.set_playback(playback);
    const auto start = std::chrono::steady_clock::now();
    Progress progress(progress_s);
    if (!raw_out.empty()) {
        std::FILE* out = raw_out == "-" ? stdout : std::fopen(raw_out.c_str(), "wb");
        if (!out) {
            print_error("replay", "cannot write '" + raw_out + "': " + std::strerror(errno));
            return kExitError;
        }
        CapturePiece piece;
        uint64_t bytes = 0, chunks = 0;
        bool write_ok = true;
        while (!interrupted() && reader.next_piece(piece)) {
            wait_for(start, piece.due_ns);
            if (interrupted()) {
                break; // not yet due: stopped before it
            }
            write_ok = std::fwrite(piece.bytes.data(), 1, piece.bytes.size(), out) == piece.bytes.size() &&
                       (fast || std::fflush(out) == 0);
            if (!write_ok) {
                break;
            }
            bytes += piece.bytes.size();
            ++chunks;
            if (progress.due()) {
                std::fprintf(stderr, "replay: %.0f s, %llu chunks, %llu bytes\n", progress.elapsed_s(),
                             static_cast<unsigned long long>(chunks), static_cast<unsigned long long>(bytes));
            }
        }
        write_ok = write_ok && std::fflush(out) == 0 && !std::ferror(out);
        if (out != stdout) {
            write_ok = std::fclose(out) == 0 && write_ok;
        }
        if (!write_ok) {
            return output_failed(("'" + raw_out + "'").c_str());
        }
        std::fprintf(stderr, "replay: %llu chunks, %llu bytes%s\n", static_cast<unsigned long long>(chunks),
                     static_cast<unsigned long long>(bytes), damage_summary(reader.source_stats()).c_str());
        return playback_status(reader.source_stats(), path);
    }

    auto frame = std::make_unique<AnyFrame>();
    std::string line;
    double t = 0;
    uint64_t frames = 0;
    while (!interrupted() && reader.next(*frame, t)) {
        wait_for(start, reader.due_ns());
        if (interrupted()) {
            break; // not yet due: stopped before it
        }
        line.clear();
        append_frame_json(*frame, line);
        line += '\n';
        if (std::fwrite(line.data(), 1, line.size(), stdout) != line.size() ||
            (!fast && std::fflush(stdout) != 0)) {
            return output_failed("the output");
        }
        ++frames;
        if (progress.due()) {
            std::fprintf(stderr, "replay: %.0f s, %llu frames\n", progress.elapsed_s(),
                         static_cast<unsigned long long>(frames));
        }
        if (max_frames && frames >= max_frames) {
            break;
        }
    }
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        return output_failed("the output");
    }
    const FramerStats& s = reader.stats();
    std::fprintf(
        stderr, "replay: %llu frames, %llu bytes, %llu resyncs, %llu bytes skipped, %llu undecodable%s\n",
        static_cast<unsigned long long>(frames), static_cast<unsigned long long>(s.bytes),
        static_cast<unsigned long long>(s.resyncs), static_cast<unsigned long long>(s.bytes_skipped),
        static_cast<unsigned long long>(reader.undecodable()), damage_summary(reader.source_stats()).c_str());
    if (frames == 0 && !interrupted()) {
        std::fprintf(stderr,
                     "replay: warning: 0 frames; is '%s' a capture or a raw stream of Axis frames? "
                     "(`axis-mocap decode` lists what it finds)\n",
                     path.c_str());
    }
    return playback_status(reader.source_stats(), path);
}

} // namespace

AXIS_CLI_COMMAND(
    replay, "replay",
    "replay FILE [--fast] [--json | --raw OUT | --tcp PORT | --udp HOST:PORT]   play a capture back",
    run_replay);

} // namespace axis::cli
