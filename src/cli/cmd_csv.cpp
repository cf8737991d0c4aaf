// axis-mocap csv: Calc (or BVH) frames to CSV with Axis Studio-style column names, from a
// capture / raw stream file or from a live stream.
#include "command.h"
#include "net_cli.h"
#include "output_file.h"
#include "progress.h"
#include "terminal_text.h"

#include "core/io/csv_writer.h"
#include "core/net/receiver.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

namespace axis::cli {

namespace {

struct Filter {
    int kind = -1; // 0 = bvh kinds, 1 = calc kinds
    int64_t avatar = -1;
    uint64_t rejected = 0;
    bool accepts(const AnyFrame& f) {
        const int k = f.kind == FrameKind::Bvh || f.kind == FrameKind::BvhString ? 0 : 1;
        if (kind < 0) {
            kind = k;
        }
        const bool ok = k == kind && (avatar < 0 || int64_t(f.avatar_index()) == avatar);
        rejected += !ok;
        return ok;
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
    SimulatorConfig sim; // --sim: what cfg.source opens
    std::string file, out_path;
    bool live = false, force = false;
    Filter filter;
    RotationOrder order = kDefaultRotationOrder;
    int skeleton = 0;
    uint64_t max_frames = 0;
    double duration = 0, progress_s = 5;
    ArgParser args(
        "csv", "(FILE | HOST:PORT | --udp PORT | --sim [options]) [-o OUT.csv] [options]",
        "One CSV row per frame, with Axis Studio-style column names. Without --kind, the first frame\n"
        "decides between Calc and BVH columns. Live sources stop after N frames, S seconds,\n"
        "Ctrl-C / SIGTERM, or when a TCP server closes the connection.");
    args.positional("FILE | HOST:PORT", "a capture or raw stream file (- for stdin), or a TCP server",
                    [&](const std::string& v, std::string& why) {
                        if (live || !file.empty()) {
                            why = "more than one source ('" + v + "')";
                            return false;
                        }
                        if (!parse_tcp_target(v, cfg)) {
                            file = v;
                        } else {
                            live = true;
                        }
                        return true;
                    });
    args.text("-o,--output", "OUT", "the CSV file (default: stdout)", out_path);
    args.flag("--force", "overwrite OUT if it exists (never FILE itself)", force);
    // One --kind: which frames become rows, and (with --sim) what the simulator sends.
    args.add("--kind", "calc|bvh|bvh-a|string",
             "rows from Calc or BVH frames (with --sim: the simulated kind)",
             [&](const std::string& v, std::string& why) {
                 if (!parse_sim_packet_kind(v, sim.kind)) {
                     why = "'" + v + "' is not one of calc, bvh, bvh-a, string";
                     return false;
                 }
                 filter.kind = sim.kind == SimPacketKind::Calc ? 1 : 0;
                 return true;
             });
    args.integer("--avatar", "N", "only this avatar index", 0, UINT32_MAX, filter.avatar);
    add_order_option(args, "BVH rotation channel names (with --sim: the simulated order)",
                     {&order, &sim.rotation_order});
    args.choice("--skeleton", "bone names: Axis Studio or Axis Neuron (default studio)", {"studio", "neuron"},
                skeleton);
    add_frames_option(args, max_frames, "stop after N rows, one per frame");
    add_duration_option(args, duration);
    add_progress_option(args, progress_s);
    add_live_source_options(args, cfg, sim, live, false, false);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    if (live && !file.empty()) {
        return args.usage_error("give either FILE or a live source, not both");
    }
    if (!live && file.empty()) {
        return args.usage_error("no source: give FILE, HOST:PORT, --udp PORT or --sim");
    }
    std::vector<std::string> inputs{file};
    if (live && cfg.transport == Transport::Simulated && sim.source != SimSource::Procedural) {
        inputs.push_back(sim.path); // --sim --capture FILE / --bvh FILE
    }
    if (std::string why; !out_path.empty() && !output_allowed(out_path, force, inputs, why)) {
        print_error("csv", why);
        return kExitError;
    }
    std::FILE* out =
        out_path.empty() || out_path == "-"
            ? stdout
            : std::fopen(out_path.c_str(), "wb"); // "\n" on every platform: the same file everywhere
    if (!out) {
        print_error("csv", "cannot write '" + out_path + "': " + std::strerror(errno));
        return kExitError;
    }
    CsvWriter writer(out, skeleton == 1 ? SkeletonKind::AxisNeuron : SkeletonKind::AxisStudio, order);
    auto frame = std::make_unique<AnyFrame>();
    uint64_t seen = 0;
    int status = kExitOk;
    Progress progress(progress_s);
    auto report_progress = [&]() {
        if (progress.due()) {
            std::fprintf(stderr, "csv: %.0f s, %llu rows\n", progress.elapsed_s(),
                         static_cast<unsigned long long>(writer.rows()));
        }
    };
    install_interrupt_handler();
    if (!live) {
        FileFrameReader reader;
        std::string error;
        if (!reader.open(file, &error)) {
            print_error("csv", error);
            return kExitError;
        }
        double t = 0;
        while (!interrupted() && !std::ferror(out) && reader.next(*frame, t)) {
            if (filter.accepts(*frame)) {
                write_frame(writer, t, *frame);
                if (max_frames && ++seen >= max_frames) {
                    break;
                }
            }
            report_progress();
        }
        if (reader.read_failed()) {
            print_error("csv", "error reading '" + file + "': " + reader.error());
            status = kExitError;
        } else if (reader.damage().any()) {
            std::fprintf(stderr, "csv: %s\n", damage_summary(reader.source_stats()).substr(2).c_str());
            status = kExitDamaged;
        }
    } else {
        cfg.enable_record_queue = true;
        Receiver rx;
        std::string error;
        if (!rx.start(cfg, &error)) {
            print_error("csv", error);
            return kExitError;
        }
        const auto start = std::chrono::steady_clock::now();
        int64_t first_ns = -1;
        bool was_connected = false, stop = false;
        ReceiverEvent ev;
        FrameInfo info;
        while (!interrupted() && !stop && !std::ferror(out)) {
            while (rx.poll_event(ev)) {
                was_connected |= ev.type == ReceiverEventType::Connected;
                stop |= ev.type == ReceiverEventType::Disconnected && was_connected;
                if (ev.type == ReceiverEventType::Error) {
                    std::fprintf(stderr, "csv: %s\n", terminal_safe(ev.message_view()).c_str());
                }
            }
            // Frames that arrived before a disconnect are still written. Bounded, so that a
            // source faster than the output cannot keep the loop from seeing the deadline.
            for (int n = 0; n < 1024 && rx.pop_recorded(*frame, &info); ++n) {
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
            report_progress();
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        rx.stop();
        if (rx.stats().record_overflows) {
            print_error("csv", std::to_string(rx.stats().record_overflows) +
                                   " frames lost (record queue overflow): the CSV misses rows");
            status = kExitError;
        }
    }
    bool write_ok = std::fflush(out) == 0 && !std::ferror(out);
    if (out != stdout) {
        write_ok = std::fclose(out) == 0 && write_ok;
    }
    if (!write_ok) {
        print_error("csv", "cannot write '" + (out_path.empty() ? std::string("stdout") : out_path) +
                               "': " + std::strerror(errno));
        return kExitError;
    }
    std::fprintf(stderr, "csv: %llu rows, %llu frames skipped (other layout)\n",
                 static_cast<unsigned long long>(writer.rows()),
                 static_cast<unsigned long long>(writer.skipped()));
    if (writer.rows() == 0) {
        std::fprintf(stderr, "csv: warning: 0 rows; %s\n",
                     filter.rejected > 0 ? "every frame was of another kind or avatar (see --kind, --avatar)"
                                         : "no frame arrived (is the source streaming? check the port)");
    }
    return status;
}

} // namespace

AXIS_CLI_COMMAND(csv, "csv",
                 "csv (FILE | HOST:PORT | --udp PORT | --sim) [-o OUT] [--kind calc|bvh]   frames -> CSV "
                 "(Axis Studio column names)",
                 run_csv);

} // namespace axis::cli
