// axis-mocap serve: the built-in Axis Studio simulator on the network (TCP server and/or UDP).
#include "command.h"
#include "net_cli.h"
#include "sim_commands_cli.h"
#include "terminal_text.h"

#include "core/net/socket.h"
#include "core/sim/sim_server.h"

#include <chrono>
#include <cstdio>
#include <thread>

namespace axis::cli {

namespace {

int run_serve(int argc, char** argv) {
    SimServerConfig cfg;
    cfg.tcp = false;
    uint64_t max_frames = 0;
    double duration = 0;
    ArgParser args(
        "serve", "[--tcp PORT] [--udp HOST:PORT] [options]",
        "Streams like Axis Studio: a TCP server (default port 7001; 0 picks a free port) and/or UDP\n"
        "datagrams to HOST:PORT. Prints \"serving tcp ADDR:PORT\" on stdout once listening, and\n"
        "clients connecting and leaving on stderr.");
    args.port("--tcp", "serve TCP on this port (0: any free port)", cfg.tcp_port, true);
    args.text("--host", "ADDR", "the TCP listen address (default 127.0.0.1; 0.0.0.0: every interface)",
              cfg.tcp_host);
    add_udp_destination(args, "send UDP datagrams to HOST:PORT", cfg.udp_host, cfg.udp_port, cfg.udp);
    args.integer("--split", "BYTES", "split UDP datagrams above BYTES, like Axis Neuron on macOS (1024)", 1,
                 65507, cfg.udp_split);
    add_frames_option(args, max_frames,
                      "stop after N frames, rounded up to whole batches of one frame per avatar");
    add_duration_option(args, duration);
    args.integer("--wait-clients", "N", "TCP: hold the stream until N clients are connected", 0, 16,
                 cfg.wait_for_clients);
    add_sim_options(args, cfg.sim);
    add_sim_commands_options(args, cfg.sim);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    cfg.tcp = args.given("--tcp") || !cfg.udp; // TCP 7001: Axis Studio's usual BVH broadcast port
    // One batch holds one frame per avatar, two with BVH and Calc together (a capture source: one
    // recorded chunk).
    const uint64_t per_batch = cfg.sim.source == SimSource::Capture
                                   ? 1
                                   : uint64_t(cfg.sim.avatar_count) * (cfg.sim.with_calc ? 2 : 1);
    cfg.max_batches = (max_frames + per_batch - 1) / per_batch;
    SimServer server;
    std::string error;
    if (!server.start(cfg, &error)) {
        print_error("serve", error);
        return kExitError;
    }
    install_interrupt_handler();
    if (cfg.tcp) {
        std::printf("serving tcp %s:%u\n", cfg.tcp_host.c_str(), unsigned(server.tcp_port()));
    }
    if (cfg.udp) {
        std::printf("serving udp to %s:%u\n", cfg.udp_host.c_str(), unsigned(cfg.udp_port));
        std::printf("commands udp %s:%u\n", cfg.tcp_host.c_str(), unsigned(server.udp_port()));
    }
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    int clients = 0;
    auto print_log = [&server]() {
        for (std::string line; server.next_log(line);) {
            std::fprintf(stderr, "serve: %s\n", terminal_safe(line).c_str()); // take names come from peers
        }
    };
    uint64_t refused = 0;
    auto log_clients = [&]() {
        if (const uint64_t r = server.clients_refused(); r != refused) {
            std::fprintf(stderr,
                         "serve: refused %llu client(s): %d connected, the limit (%llu refused in all)\n",
                         static_cast<unsigned long long>(r - refused), cfg.max_clients,
                         static_cast<unsigned long long>(r));
            refused = r;
        }
        const int now = server.clients();
        if (now != clients) {
            std::fprintf(stderr, "serve: client %s (%d connected)\n", now > clients ? "connected" : "left",
                         now);
            clients = now;
        }
        print_log();
    };
    while (!interrupted() && server.running()) {
        if (duration > 0 &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration) {
            break;
        }
        server.wait_finished(20);
        log_clients();
    }
    log_clients();
    const uint64_t batches = server.batches_sent(), bytes = server.bytes_sent();
    server.stop(); // bounded, even with a take writer blocked (it is abandoned, with a log line)
    print_log();
    // A capture plays as replay plays it (core/sim/capture_source.h), damage reported the same way.
    const bool capture = cfg.sim.source == SimSource::Capture;
    const CaptureSourceStats stats = capture ? server.capture_stats() : CaptureSourceStats{};
    std::fprintf(stderr, "serve: %llu frames (%llu batches of %llu), %llu bytes%s\n",
                 static_cast<unsigned long long>(batches * per_batch),
                 static_cast<unsigned long long>(batches), static_cast<unsigned long long>(per_batch),
                 static_cast<unsigned long long>(bytes), damage_summary(stats).c_str());
    if (const uint64_t incomplete = server.incomplete_takes()) {
        print_error("serve", std::to_string(incomplete) + " take(s) incomplete (see above)");
        return kExitError;
    }
    if (stats.read_failed) {
        print_error("serve", "error reading '" + cfg.sim.path + "': " + stats.error);
        return kExitError;
    }
    return stats.damage.any() ? kExitDamaged : kExitOk;
}

} // namespace

AXIS_CLI_COMMAND(
    serve, "serve",
    "serve [--tcp PORT] [--udp HOST:PORT] [--kind ...] [--rate HZ] [--avatars N] ...   Axis Studio "
    "simulator",
    run_serve);

} // namespace axis::cli
