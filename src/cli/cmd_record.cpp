// axis-mocap record: the raw stream into a capture file, with receive times per chunk.
#include "command.h"
#include "net_cli.h"
#include "progress.h"
#include "terminal_text.h"

#include "core/net/receiver.h"

#include <chrono>
#include <cstdio>
#include <sys/stat.h>
#include <thread>

namespace axis::cli {

namespace {

bool is_regular_file(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Frames in the capture as it is on disk, so the count reported is what the file holds.
bool frames_in_file(const std::string& path, uint64_t& frames) {
    FileFrameReader reader;
    std::string error;
    if (!is_regular_file(path) || !reader.open(path, &error)) {
        return false;
    }
    auto frame = std::make_unique<AnyFrame>();
    double t = 0;
    frames = 0;
    while (reader.next(*frame, t)) {
        ++frames;
    }
    frames += reader.undecodable();
    return !reader.read_failed();
}

int run_record(int argc, char** argv) {
    ReceiverConfig cfg;
    bool have_source = false, keep_going = false, force = false;
    std::string out;
    uint64_t max_frames = 0;
    double duration = 0, progress_s = 5;
    ArgParser args(
        "record", "(HOST:PORT | --udp PORT | --sim [options]) -o FILE [options]",
        "Writes the raw stream into a capture file (docs/capture_format.md). Stops after N frames,\n"
        "S seconds, Ctrl-C / SIGTERM, or (TCP) when the server closes the connection, unless\n"
        "--keep-going (then it reconnects and keeps recording).");
    add_tcp_target(args, cfg, have_source);
    args.text("-o,--output", "FILE", "the capture file to write (required)", out);
    args.flag("--force", "overwrite FILE if it exists", force);
    add_frames_option(args, max_frames);
    add_duration_option(args, duration);
    args.flag("--keep-going", "TCP: reconnect after the server closes the connection", keep_going);
    add_progress_option(args, progress_s);
    add_live_source_options(args, cfg, have_source);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    if (!have_source) {
        return args.usage_error("no source: give HOST:PORT, --udp PORT or --sim");
    }
    if (out.empty()) {
        return args.usage_error("-o FILE is required");
    }
    if (!force && is_regular_file(out)) {
        print_error("record", "'" + out + "' exists; use --force to overwrite it");
        return kExitError;
    }
    // Before start(): opening a FIFO blocks until someone reads it.
    install_interrupt_handler();
    exit_if_stuck_after_interrupt("record", 800);
    cfg.capture_path = out;
    Receiver rx;
    std::string error;
    if (!rx.start(cfg, &error)) {
        print_error("record", error);
        return kExitError;
    }
    const auto start = std::chrono::steady_clock::now();
    Progress progress(progress_s);
    bool was_connected = false;
    ReceiverEvent ev;
    auto drain_events = [&]() {
        bool closed = false;
        while (rx.poll_event(ev)) {
            const std::string message = terminal_safe(ev.message_view());
            if (ev.type == ReceiverEventType::Connected) {
                was_connected = true;
                std::fprintf(stderr, "record: connected (%s)\n", message.c_str());
            } else if (ev.type == ReceiverEventType::Disconnected) {
                std::fprintf(stderr, "record: disconnected (%s)\n", message.c_str());
                closed |= was_connected;
            } else if (ev.type == ReceiverEventType::Error) {
                std::fprintf(stderr, "record: %s\n", message.c_str());
            } else if (ev.type == ReceiverEventType::AvatarAdded) {
                std::fprintf(stderr, "record: avatar %u \"%s\"\n", ev.avatar_index,
                             terminal_safe(ev.avatar_name.view()).c_str());
            }
        }
        return closed;
    };
    while (!interrupted()) {
        const bool closed = drain_events();
        if ((closed && !keep_going) || rx.capture_failed() ||
            (max_frames && rx.stats().frames >= max_frames)) {
            break;
        }
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (duration > 0 && elapsed >= duration) {
            break;
        }
        if (progress.due()) {
            const ReceiverStats s = rx.stats();
            std::fprintf(stderr, "record: %.0f s, %llu frames, %llu bytes\n", elapsed,
                         static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.bytes));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    rx.stop(); // closes the capture
    output_unblocked();
    drain_events(); // a failed close is reported last
    const ReceiverStats s = rx.stats();
    uint64_t in_file = s.frames;
    const bool verified = frames_in_file(out, in_file);
    std::fprintf(stderr, "record: %llu frames, %llu bytes, %llu resyncs -> %s\n",
                 static_cast<unsigned long long>(in_file), static_cast<unsigned long long>(s.bytes),
                 static_cast<unsigned long long>(s.resyncs), out.c_str());
    if (rx.capture_failed()) {
        print_error("record", "the capture is incomplete: " + std::to_string(in_file) + " of " +
                                  std::to_string(s.frames) + " frames received are in '" + out + "'");
        return kExitError;
    }
    if (verified && in_file != s.frames) {
        print_error("record", std::to_string(s.frames) + " frames received but " + std::to_string(in_file) +
                                  " in '" + out + "'");
        return kExitError;
    }
    if (s.frames == 0) {
        std::fprintf(stderr,
                     "record: warning: 0 frames; is the source streaming? (Axis Studio: enable the BVH "
                     "broadcast; check the address, the port and TCP vs --udp)\n");
    }
    return kExitOk;
}

} // namespace

AXIS_CLI_COMMAND(
    record, "record",
    "record (HOST:PORT | --udp PORT | --sim) -o FILE [--frames N] [--duration S]   raw stream -> "
    "capture file",
    run_record);

} // namespace axis::cli
