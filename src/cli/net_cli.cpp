#include "net_cli.h"

#include "core/net/socket.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

namespace axis::cli {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
void on_signal(int) {
    g_interrupted = 1;
}

bool parse_int(const char* text, long lo, long hi, long& out) {
    char* end = nullptr;
    long v = std::strtol(text, &end, 10);
    if (!end || *end || end == text || v < lo || v > hi) {
        return false;
    }
    out = v;
    return true;
}
} // namespace

bool interrupted() {
    return g_interrupted != 0;
}

void install_interrupt_handler() {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
}

const char* const kSimOptionsUsage =
    "[--kind bvh|bvh-a|string|calc|bvh+calc] [--rate 60|90|120|240] [--avatars N] [--names a,b,...] [--order YXZ] "
    "[--no-disp] [--ref] [--bvh FILE | --capture FILE] [--once]";

bool parse_sim_option(int argc, char** argv, int& i, SimulatorConfig& sim, std::string& error) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
        if (i + 1 >= argc) {
            error = a + " needs a value";
            return nullptr;
        }
        return argv[++i];
    };
    long n = 0;
    if (a == "--kind") {
        const char* v = value();
        if (v && !parse_sim_packets(v, sim)) {
            error = std::string("unknown --kind '") + v + "' (bvh, bvh-a, string, calc, or bvh+calc)";
        }
    } else if (a == "--rate") {
        const char* v = value();
        if (v && !parse_int(v, 1, 10000, n)) {
            error = "--rate wants a frequency in Hz (60, 90, 120, 240)";
        }
        sim.rate_hz = int(n);
    } else if (a == "--avatars") {
        const char* v = value();
        if (v && !parse_int(v, 1, 64, n)) {
            error = "--avatars wants 1..64";
        }
        sim.avatar_count = int(n);
    } else if (a == "--names") {
        const char* v = value();
        sim.avatar_names.clear();
        for (std::string rest = v ? v : ""; !rest.empty();) {
            size_t comma = rest.find(',');
            sim.avatar_names.push_back(rest.substr(0, comma));
            rest = comma == std::string::npos ? std::string() : rest.substr(comma + 1);
        }
        if (int(sim.avatar_names.size()) > sim.avatar_count) {
            sim.avatar_count = int(sim.avatar_names.size());
        }
    } else if (a == "--order") {
        const char* v = value();
        auto order = v ? parse_rotation_order(v) : std::nullopt;
        if (v && !order) {
            error = std::string("unknown --order '") + v + "' (XYZ, XZY, YXZ, YZX, ZXY, ZYX)";
        } else if (order) {
            sim.rotation_order = *order;
        }
    } else if (a == "--no-disp") {
        sim.with_disp = false;
    } else if (a == "--ref") {
        sim.with_ref = true;
    } else if (a == "--bvh" || a == "--capture") {
        const char* v = value();
        sim.source = a == "--bvh" ? SimSource::BvhFile : SimSource::Capture;
        sim.path = v ? v : "";
    } else if (a == "--once") {
        sim.loop = false;
    } else {
        return false;
    }
    return true;
}

bool parse_tcp_target(const std::string& text, ReceiverConfig& cfg) {
    std::string host;
    uint16_t port = 0;
    if (!parse_host_port(text, host, port) || port == 0) {
        return false;
    }
    cfg.transport = Transport::Tcp;
    cfg.host = host;
    cfg.port = port;
    return true;
}

bool parse_live_source_option(int argc, char** argv, int& i, ReceiverConfig& cfg, bool& have_source,
                              std::string& error) {
    const std::string a = argv[i];
    if (a == "--udp" && i + 1 < argc) {
        char* end = nullptr;
        long port = std::strtol(argv[++i], &end, 10);
        if (*end != 0 || port <= 0 || port > 65535) {
            error = std::string("--udp wants a local port number, not '") + argv[i] + "'";
            return true;
        }
        cfg.transport = Transport::Udp;
        cfg.host = "0.0.0.0";
        cfg.port = uint16_t(port);
        have_source = true;
        return true;
    }
    if (a == "--sim") {
        cfg.transport = Transport::Simulated;
        have_source = true;
        return true;
    }
    if (parse_sim_option(argc, argv, i, cfg.sim, error)) {
        return true;
    }
    if (!have_source && !a.empty() && a[0] != '-' && parse_tcp_target(a, cfg)) {
        have_source = true;
        return true;
    }
    return false;
}

bool FileFrameReader::open(const std::string& path, std::string* error) {
    std::FILE* f = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
    if (!f) {
        if (error) {
            *error = "cannot open '" + path + "': " + std::strerror(errno);
        }
        return false;
    }
    uint8_t head[8] = {};
    size_t n = f == stdin ? 0 : std::fread(head, 1, sizeof head, f);
    capture_ = axis::is_capture(head, n);
    if (capture_) {
        std::fclose(f);
        return reader_.open(path, error);
    }
    if (f != stdin) {
        std::fseek(f, 0, SEEK_SET);
    }
    raw_ = f;
    return true;
}

Framer& FileFrameReader::framer_for(uint32_t ipv4, uint16_t port) {
    for (Source& s : sources_) {
        if (s.ipv4 == ipv4 && s.port == port) {
            return *s.framer;
        }
    }
    sources_.push_back(Source{ipv4, port, std::make_unique<Framer>()});
    return *sources_.back().framer;
}

bool FileFrameReader::next_chunk(CaptureChunk& chunk) {
    if (capture_) {
        std::string error;
        bool ok = reader_.next(chunk, &error);
        if (!ok && !error.empty()) {
            std::fprintf(stderr, "capture: %s\n", error.c_str());
        }
        return ok;
    }
    if (!raw_) {
        return false;
    }
    chunk.bytes.resize(1 << 16);
    size_t n = std::fread(chunk.bytes.data(), 1, chunk.bytes.size(), raw_);
    chunk.bytes.resize(n);
    if (n == 0 && std::ferror(raw_)) {
        read_failed_ = true;
    }
    chunk.time_ns = 0;
    chunk.source_ipv4 = 0;
    chunk.source_port = 0;
    return n > 0;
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
        if (!next_chunk(chunk_)) {
            return false;
        }
        current_ = &framer_for(chunk_.source_ipv4, chunk_.source_port);
        current_time_ = double(chunk_.time_ns) / 1e9;
        bytes_ += chunk_.bytes.size();
        current_->feed(chunk_.bytes.data(), chunk_.bytes.size());
    }
}

FramerStats FileFrameReader::stats() const {
    FramerStats t;
    t.frames = frames_;
    t.bytes = bytes_;
    for (const Source& s : sources_) {
        t.resyncs += s.framer->stats().resyncs;
        t.bytes_skipped += s.framer->stats().bytes_skipped;
        t.command_packets += s.framer->stats().command_packets;
    }
    return t;
}

size_t FileFrameReader::buffered() const {
    size_t n = 0;
    for (const Source& s : sources_) {
        n += s.framer->buffered();
    }
    return n;
}

} // namespace axis::cli
