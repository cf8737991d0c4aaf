#include "net_cli.h"

#include "core/net/socket.h"
#include "core/sim/simulated_source.h"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace axis::cli {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
std::atomic<bool> g_output_unblocked{false};
void on_signal(int) {
    if (g_interrupted) {
        std::_Exit(kExitInterrupted); // the second signal: the user means it
    }
    g_interrupted = 1;
}
} // namespace

bool interrupted() {
    return g_interrupted != 0;
}

void install_interrupt_handler() {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
}

void exit_if_stuck_after_interrupt(const char* command, int grace_ms) {
    std::thread([command, grace_ms] {
        while (!interrupted()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(grace_ms));
        if (g_output_unblocked.load()) {
            return;
        }
        // Still here: a write blocks (a full pipe, a stalled disk). What is buffered is lost.
        std::fprintf(stderr,
                     "axis-mocap %s: interrupted, but the output is blocked; exiting without finishing it\n",
                     command);
        std::_Exit(kExitError);
    }).detach();
}

void output_unblocked() {
    g_output_unblocked.store(true);
}

void add_sim_options(ArgParser& args, SimulatorConfig& sim, bool with_kind, bool with_order) {
    if (with_kind) {
        args.add("--kind", "bvh|bvh-a|string|calc|bvh+calc", "simulated packets (default bvh)",
                 [&sim](const std::string& v, std::string& why) {
                     if (!parse_sim_packets(v, sim)) {
                         why = "unknown --kind '" + v + "' (bvh, bvh-a, string, calc, or bvh+calc)";
                         return false;
                     }
                     return true;
                 });
    }
    if (with_order) {
        add_order_option(args, "simulated BVH rotation order (default YXZ)", {&sim.rotation_order});
    }
    args.integer("--rate", "HZ",
                 "simulated frame rate, " + std::to_string(kMinSimRateHz) + ".." +
                     std::to_string(kMaxSimRateHz) + " (Axis Studio: 60, 90, 120, 240; default 60)",
                 kMinSimRateHz, kMaxSimRateHz, sim.rate_hz);
    args.integer("--avatars", "N", "simulated avatars, 1.." + std::to_string(kMaxSimAvatars) + " (default 1)",
                 1, kMaxSimAvatars, sim.avatar_count);
    args.add("--names", "A,B,...", "simulated avatar names", [&sim](const std::string& v, std::string&) {
        sim.avatar_names.clear();
        for (std::string rest = v; !rest.empty();) {
            size_t comma = rest.find(',');
            sim.avatar_names.push_back(rest.substr(0, comma));
            rest = comma == std::string::npos ? std::string() : rest.substr(comma + 1);
        }
        if (int(sim.avatar_names.size()) > sim.avatar_count) {
            sim.avatar_count = int(sim.avatar_names.size());
        }
        return true;
    });
    args.add("--no-disp", "", "simulated BVH without displacement channels",
             [&sim](const std::string&, std::string&) {
                 sim.with_disp = false;
                 return true;
             });
    args.add("--ref", "", "simulated BVH with a reference node", [&sim](const std::string&, std::string&) {
        sim.with_ref = true;
        return true;
    });
    args.add("--bvh", "FILE", "motion source: a BVH file", [&sim](const std::string& v, std::string&) {
        sim.source = SimSource::BvhFile;
        sim.path = v;
        return true;
    });
    args.add("--capture", "FILE", "motion source: a capture file, as recorded",
             [&sim](const std::string& v, std::string&) {
                 sim.source = SimSource::Capture;
                 sim.path = v;
                 return true;
             });
    args.add("--once", "", "play a file source once instead of looping",
             [&sim](const std::string&, std::string&) {
                 sim.loop = false;
                 return true;
             });
}

void add_order_option(ArgParser& args, std::string help, std::vector<RotationOrder*> targets) {
    args.add("--order", "XYZ", std::move(help), [targets](const std::string& v, std::string& why) {
        auto order = parse_rotation_order(v);
        if (!order) {
            why = "unknown --order '" + v + "' (XYZ, XZY, YXZ, YZX, ZXY, ZYX)";
            return false;
        }
        for (RotationOrder* t : targets) {
            *t = *order;
        }
        return true;
    });
}

void add_udp_destination(ArgParser& args, std::string help, std::string& host, uint16_t& port,
                         bool& enabled) {
    args.add("--udp", "HOST:PORT", std::move(help),
             [&host, &port, &enabled](const std::string& v, std::string& why) {
                 if (!parse_host_port(v, host, port) || port == 0) {
                     why = "'" + v + "' is not HOST:PORT";
                     return false;
                 }
                 enabled = true;
                 return true;
             });
}

void add_live_source_options(ArgParser& args, ReceiverConfig& cfg, SimulatorConfig& sim, bool& have_source,
                             bool with_kind, bool with_order) {
    args.add("--udp", "PORT", "receive UDP datagrams on this local port",
             [&cfg, &have_source](const std::string& v, std::string& why) {
                 int64_t port = 0;
                 if (have_source) {
                     why = "more than one source (--udp " + v + ")";
                     return false;
                 }
                 if (!parse_integer(v, 1, 65535, port, why)) {
                     why = "'" + v + "' is not a port number (1..65535)";
                     return false;
                 }
                 cfg.transport = Transport::Udp;
                 cfg.host = "0.0.0.0";
                 cfg.port = uint16_t(port);
                 have_source = true;
                 return true;
             });
    args.add("--sim", "", "the built-in simulator instead of the network (with the options below)",
             [&cfg, &sim, &have_source](const std::string&, std::string& why) {
                 if (have_source) {
                     why = "more than one source (--sim)";
                     return false;
                 }
                 cfg.transport = Transport::Simulated;
                 // By reference: the options after --sim still change `sim` before start().
                 cfg.source = [&sim](std::string* error) { return simulated_source(sim)(error); };
                 have_source = true;
                 return true;
             });
    add_sim_options(args, sim, with_kind, with_order);
}

bool parse_tcp_target(const std::string& text, ReceiverConfig& cfg) {
    std::string host;
    uint16_t port = 0;
    const size_t colon = text.rfind(':');
    int64_t n = 0;
    std::string why;
    // parse_host_port is lenient about the port; the CLI is not.
    if (colon == std::string::npos || !parse_integer(text.substr(colon + 1), 1, 65535, n, why) ||
        !parse_host_port(text, host, port) || port != n) {
        return false;
    }
    cfg.transport = Transport::Tcp;
    cfg.host = host;
    cfg.port = port;
    return true;
}

void add_tcp_target(ArgParser& args, ReceiverConfig& cfg, bool& have_source) {
    args.positional("HOST:PORT", "a TCP server, e.g. Axis Studio's BVH broadcast at 127.0.0.1:7001",
                    [&cfg, &have_source](const std::string& v, std::string& why) {
                        if (have_source) {
                            why = "more than one source ('" + v + "')";
                            return false;
                        }
                        if (!parse_tcp_target(v, cfg)) {
                            why = "'" + v + "' is not HOST:PORT (port 1..65535)";
                            return false;
                        }
                        have_source = true;
                        return true;
                    });
}

void add_frames_option(ArgParser& args, uint64_t& frames, const char* what) {
    args.integer("--frames", "N", std::string(what) + " (every avatar's frames counted)", 1, INT64_MAX,
                 frames);
}

void add_duration_option(ArgParser& args, double& seconds) {
    args.number("--duration", "S", "stop after S seconds", 1e-3, 1e9, seconds);
}

bool FileFrameReader::open(const std::string& path, std::string* error) {
    return source_.open(path, error);
}

bool FileFrameReader::next(AnyFrame& frame, double& time_s, RawFrame* raw_out) {
    for (;;) {
        while (next_frame_ < piece_.frames.size()) {
            const CaptureFrameRef& f = piece_.frames[next_frame_++];
            const RawFrame raw{f.kind, piece_.bytes.data() + f.offset, f.size};
            ++frames_;
            if (!decode(raw, frame, error_log_ ? &error_ : nullptr)) {
                ++undecodable_;
                if (error_log_) {
                    std::fprintf(error_log_, "frame %llu (%s, %zu bytes) not decoded: %s\n",
                                 static_cast<unsigned long long>(frames_),
                                 std::string(to_string(raw.kind)).c_str(), raw.size, error_.c_str());
                }
                continue;
            }
            time_s = double(piece_.time_ns) / 1e9;
            if (raw_out) {
                *raw_out = raw;
            }
            return true;
        }
        next_frame_ = 0;
        if (!source_.next(piece_)) {
            piece_.frames.clear();
            return false;
        }
    }
}

} // namespace axis::cli
