// axis-mocap serve: the built-in Axis Studio simulator on the network (TCP server and/or UDP).
#include "command.h"
#include "net_cli.h"
#include "sim_commands_cli.h"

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
    std::fprintf(stderr,
                 "usage: axis-mocap serve [--tcp PORT] [--host ADDR] [--udp HOST:PORT] [--split BYTES]\n"
                 "                        [--frames N] [--duration S] [--wait-clients N] %s\n"
                 "                        %s\n"
                 "  Streams like Axis Studio: a TCP server (default port 7001; 0 picks a free port) and/or\n"
                 "  UDP datagrams to HOST:PORT. Prints \"serving tcp ADDR:PORT\" once listening.\n",
                 kSimOptionsUsage, kSimCommandsUsage);
    return 2;
}

int run_serve(int argc, char** argv) {
    SimServerConfig cfg;
    cfg.tcp = false;
    bool tcp_given = false;
    double duration = 0;
    std::string error;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (parse_sim_option(argc, argv, i, cfg.sim, error) ||
            parse_sim_commands_option(argc, argv, i, cfg.sim, error)) {
            if (!error.empty()) {
                std::fprintf(stderr, "axis-mocap serve: %s\n", error.c_str());
                return 2;
            }
        } else if (a == "--tcp" && i + 1 < argc) {
            cfg.tcp = tcp_given = true;
            cfg.tcp_port = uint16_t(std::atoi(argv[++i]));
        } else if (a == "--host" && i + 1 < argc) {
            cfg.tcp_host = argv[++i];
        } else if (a == "--udp" && i + 1 < argc) {
            cfg.udp = true;
            if (!parse_host_port(argv[++i], cfg.udp_host, cfg.udp_port)) {
                std::fprintf(stderr, "axis-mocap serve: --udp wants HOST:PORT\n");
                return 2;
            }
        } else if (a == "--split" && i + 1 < argc) {
            cfg.udp_split = size_t(std::atol(argv[++i]));
        } else if (a == "--frames" && i + 1 < argc) {
            cfg.max_batches = uint64_t(std::atoll(argv[++i]));
        } else if (a == "--duration" && i + 1 < argc) {
            duration = std::atof(argv[++i]);
        } else if (a == "--wait-clients" && i + 1 < argc) {
            cfg.wait_for_clients = std::atoi(argv[++i]);
        } else {
            return usage();
        }
    }
    if (!cfg.udp && !tcp_given) {
        cfg.tcp = true; // Axis Studio's usual BVH broadcast port
    }
    SimServer server;
    if (!server.start(cfg, &error)) {
        std::fprintf(stderr, "axis-mocap serve: %s\n", error.c_str());
        return 1;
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
    while (!interrupted() && server.running()) {
        if (duration > 0 &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration) {
            break;
        }
        server.wait_finished(50);
    }
    const uint64_t batches = server.batches_sent(), bytes = server.bytes_sent();
    server.stop();
    std::fprintf(stderr, "serve: %llu batches (%d avatar(s) each), %llu bytes\n",
                 static_cast<unsigned long long>(batches), cfg.sim.avatar_count,
                 static_cast<unsigned long long>(bytes));
    return 0;
}

} // namespace

AXIS_CLI_COMMAND(
    serve, "serve",
    "serve [--tcp PORT] [--udp HOST:PORT] [--kind ...] [--rate HZ] [--avatars N] ...   Axis Studio "
    "simulator",
    run_serve);

} // namespace axis::cli
