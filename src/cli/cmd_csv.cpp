// axis-mocap csv: Calc (or BVH) frames to CSV with Axis Studio-style column names, from a
// capture / raw stream file or from a live stream.
#include "command.h"
#include "net_cli.h"

#include "core/io/csv_writer.h"
#include "core/net/receiver.h"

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
        "usage: axis-mocap csv (FILE | HOST:PORT | --udp PORT | --sim [sim options]) [-o OUT.csv]\n"
        "                      [--kind calc|bvh] [--avatar N] [--order YXZ] [--skeleton studio|neuron]\n"
        "                      [--frames N] [--duration S]\n"
        "  One row per frame. Without --kind, the first frame decides. Live sources stop after\n"
        "  N frames, S seconds, Ctrl-C, or when a TCP server closes the connection.\n");
    return 2;
}

struct Filter {
    int kind = -1; // 0 = bvh kinds, 1 = calc kinds
    int64_t avatar = -1;
    bool accepts(const AnyFrame& f) {
        const int k = f.kind == FrameKind::Bvh || f.kind == FrameKind::BvhString ? 0 : 1;
        if (kind < 0) {
            kind = k;
        }
        return k == kind && (avatar < 0 || int64_t(f.avatar_index()) == avatar);
    }
};

bool write_frame(CsvWriter& w, double t, const AnyFrame& f) {
    switch (f.kind) {
    case FrameKind::Bvh:
    case FrameKind::BvhString:
        return w.write(t, f.bvh);
    case FrameKind::Calc:
        return w.write(t, f.calc);
    case FrameKind::CalcLegacy:
        return w.write(t, f.legacy);
    }
    return false;
}

int run_csv(int argc, char** argv) {
    ReceiverConfig cfg;
    std::string file, out_path;
    bool live = false;
    Filter filter;
    RotationOrder order = kDefaultRotationOrder;
    SkeletonKind skeleton = SkeletonKind::AxisStudio;
    uint64_t max_frames = 0;
    double duration = 0;
    std::string error;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-o" && i + 1 < argc) {
            out_path = argv[++i];
        } else if (a == "--kind" && i + 1 < argc) {
            const std::string k = argv[++i];
            if (k != "calc" && k != "bvh") {
                return usage();
            }
            filter.kind = k == "bvh" ? 0 : 1;
        } else if (a == "--avatar" && i + 1 < argc) {
            filter.avatar = std::atoll(argv[++i]);
        } else if (a == "--order" && i + 1 < argc) {
            auto o = parse_rotation_order(argv[++i]);
            if (!o) {
                return usage();
            }
            order = *o;
        } else if (a == "--skeleton" && i + 1 < argc) {
            const std::string k = argv[++i];
            skeleton = k == "neuron" ? SkeletonKind::AxisNeuron : SkeletonKind::AxisStudio;
        } else if (a == "--frames" && i + 1 < argc) {
            max_frames = uint64_t(std::atoll(argv[++i]));
        } else if (a == "--duration" && i + 1 < argc) {
            duration = std::atof(argv[++i]);
        } else if (file.empty() && parse_live_source_option(argc, argv, i, cfg, live, error)) {
            // HOST:PORT, --udp or --sim: a live stream.
            if (!error.empty()) {
                std::fprintf(stderr, "axis-mocap csv: %s\n", error.c_str());
                return 2;
            }
        } else if (!live && file.empty() && (a == "-" || a[0] != '-')) {
            file = a;
        } else {
            return usage();
        }
    }
    if (!live && file.empty()) {
        return usage();
    }
    std::FILE* out = out_path.empty() || out_path == "-" ? stdout : std::fopen(out_path.c_str(), "w");
    if (!out) {
        std::fprintf(stderr, "axis-mocap csv: cannot write '%s': %s\n", out_path.c_str(),
                     std::strerror(errno));
        return 1;
    }
    CsvWriter writer(out, skeleton, order);
    auto frame = std::make_unique<AnyFrame>();
    uint64_t seen = 0;
    install_interrupt_handler();
    if (!live) {
        FileFrameReader reader;
        if (!reader.open(file, &error)) {
            std::fprintf(stderr, "axis-mocap csv: %s\n", error.c_str());
            return 1;
        }
        double t = 0;
        while (!interrupted() && reader.next(*frame, t)) {
            if (filter.accepts(*frame)) {
                write_frame(writer, t, *frame);
                if (max_frames && ++seen >= max_frames) {
                    break;
                }
            }
        }
    } else {
        cfg.enable_record_queue = true;
        Receiver rx;
        if (!rx.start(cfg, &error)) {
            std::fprintf(stderr, "axis-mocap csv: %s\n", error.c_str());
            return 1;
        }
        const auto start = std::chrono::steady_clock::now();
        int64_t first_ns = -1;
        bool was_connected = false, stop = false;
        ReceiverEvent ev;
        FrameInfo info;
        while (!interrupted() && !stop) {
            while (rx.poll_event(ev)) {
                was_connected |= ev.type == ReceiverEventType::Connected;
                stop |= ev.type == ReceiverEventType::Disconnected && was_connected;
                if (ev.type == ReceiverEventType::Error) {
                    std::fprintf(stderr, "csv: %s\n", ev.message);
                }
            }
            // Frames that arrived before a disconnect are still written.
            while (rx.pop_recorded(*frame, &info)) {
                if (first_ns < 0) {
                    first_ns = info.receive_ns;
                }
                if (filter.accepts(*frame)) {
                    write_frame(writer, double(info.receive_ns - first_ns) / 1e9, *frame);
                    if (max_frames && ++seen >= max_frames) {
                        stop = true;
                        break;
                    }
                }
            }
            if (duration > 0 &&
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration) {
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        rx.stop();
        if (rx.stats().record_overflows) {
            std::fprintf(stderr, "csv: %llu frames lost (record queue overflow)\n",
                         static_cast<unsigned long long>(rx.stats().record_overflows));
        }
    }
    std::fflush(out);
    if (out != stdout) {
        std::fclose(out);
    }
    std::fprintf(stderr, "csv: %llu rows, %llu frames skipped (other layout)\n",
                 static_cast<unsigned long long>(writer.rows()),
                 static_cast<unsigned long long>(writer.skipped()));
    return 0;
}

} // namespace

AXIS_CLI_COMMAND(csv, "csv",
                 "csv (FILE | HOST:PORT | --udp PORT | --sim) [-o OUT] [--kind calc|bvh]   frames -> CSV "
                 "(Axis Studio column names)",
                 run_csv);

} // namespace axis::cli
