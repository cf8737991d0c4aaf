#include "net_cli.h"

#include "core/net/socket.h"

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
    args.integer("--rate", "HZ", "simulated frame rate (60, 90, 120, 240; default 60)", 1, 10000,
                 sim.rate_hz);
    args.integer("--avatars", "N", "simulated avatars, 1..64 (default 1)", 1, 64, sim.avatar_count);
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

void add_live_source_options(ArgParser& args, ReceiverConfig& cfg, bool& have_source, bool with_kind,
                             bool with_order) {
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
             [&cfg, &have_source](const std::string&, std::string& why) {
                 if (have_source) {
                     why = "more than one source (--sim)";
                     return false;
                 }
                 cfg.transport = Transport::Simulated;
                 have_source = true;
                 return true;
             });
    add_sim_options(args, cfg.sim, with_kind, with_order);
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
    path_ = path;
    const bool is_stdin = path == "-";
    std::FILE* f = is_stdin ? stdin : std::fopen(path.c_str(), "rb");
    if (!f) {
        if (error) {
            *error = "cannot open '" + path + "': " + std::strerror(errno);
        }
        return false;
    }
    // Sniff the format from the first bytes, then hand them on: nothing is read twice, so
    // pipes, FIFOs and stdin work like files.
    uint8_t head[sizeof kCaptureMagic] = {};
    size_t n = 0;
    while (n < sizeof head) {
        size_t got = std::fread(head + n, 1, sizeof head - n, f);
        if (got == 0) {
            break;
        }
        n += got;
    }
    if (std::ferror(f)) {
        if (error) {
            *error = "cannot read '" + path + "': " + std::strerror(errno);
        }
        if (!is_stdin) {
            std::fclose(f);
        }
        return false;
    }
    capture_ = axis::is_capture(head, n);
    if (capture_) {
        reader_.set_report_boundaries(true);
        return reader_.open_stream(f, !is_stdin, head, n, path, error);
    }
    pending_.assign(head, head + n);
    raw_ = f;
    raw_owned_ = !is_stdin;
    return true;
}

bool FileFrameReader::read_chunk(CaptureChunk& chunk) {
    if (capture_) {
        std::string error;
        bool ok = reader_.next(chunk, &error);
        if (!ok && !error.empty()) {
            read_failed_ = true;
            read_error_ = error;
        }
        return ok;
    }
    if (!raw_) {
        return false;
    }
    chunk.bytes.resize(1 << 16);
    size_t n = std::min(pending_.size(), chunk.bytes.size());
    std::memcpy(chunk.bytes.data(), pending_.data(), n);
    pending_.clear();
    if (n == 0) {
        n = std::fread(chunk.bytes.data(), 1, chunk.bytes.size(), raw_);
    }
    chunk.bytes.resize(n);
    if (n == 0 && std::ferror(raw_)) {
        read_failed_ = true;
        read_error_ = std::strerror(errno);
    }
    chunk.time_ns = 0;
    chunk.source_ipv4 = 0;
    chunk.source_port = 0;
    chunk.boundary = false;
    if (n == 0 && raw_owned_) {
        std::fclose(raw_);
        raw_ = nullptr;
    }
    return n > 0;
}

bool FileFrameReader::next_chunk(CaptureChunk& chunk) {
    while (read_chunk(chunk)) {
        if (!chunk.boundary) {
            return true;
        }
        ++boundaries_;
    }
    return false;
}

bool FileFrameReader::next(AnyFrame& frame, double& time_s, RawFrame* raw_out) {
    for (;;) {
        RawFrame raw;
        while (current_ && current_->next(raw)) {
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
            time_s = current_time_;
            if (raw_out) {
                *raw_out = raw;
            }
            return true;
        }
        if (!read_chunk(chunk_)) {
            return false;
        }
        if (chunk_.boundary) {
            // Where the live receiver reset its framer(s): a partial frame must not be spliced
            // onto the next connection's bytes.
            ++boundaries_;
            senders_.clear();
            current_ = nullptr;
            continue;
        }
        current_ = &senders_.framer_for(chunk_.source_ipv4, chunk_.source_port);
        current_time_ = double(chunk_.time_ns) / 1e9;
        bytes_ += chunk_.bytes.size();
        current_->feed(chunk_.bytes.data(), chunk_.bytes.size());
    }
}

FramerStats FileFrameReader::stats() const {
    FramerStats t = senders_.stats();
    t.frames = frames_;
    t.bytes = bytes_;
    return t;
}

size_t FileFrameReader::buffered() const {
    return senders_.buffered();
}

std::string damage_summary(const FileFrameReader& reader) {
    const CaptureDamage d = reader.damage();
    if (!d.any()) {
        return "";
    }
    return ", " + std::to_string(d.chunks) + " damaged chunk(s) (" + std::to_string(d.bytes_skipped) +
           " bytes) skipped" + (d.truncated ? ", the capture ends inside a chunk" : "");
}

} // namespace axis::cli
