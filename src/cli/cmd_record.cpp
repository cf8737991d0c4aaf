// axis-mocap record: the raw stream into a capture file, with receive times per chunk.
#include "command.h"
#include "net_cli.h"
#include "output_file.h"
#include "progress.h"
#include "terminal_text.h"

#include "core/net/receiver.h"

#include <chrono>
#include <cstdio>
#include <thread>

namespace axis::cli {

namespace {

int run_record(int argc, char** argv) {
    ReceiverConfig cfg;
    SimulatorConfig sim; // --sim: what cfg.source opens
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
    add_live_source_options(args, cfg, sim, have_source);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    if (!have_source) {
        return args.usage_error("no source: give HOST:PORT, --udp PORT or --sim");
    }
    if (out.empty()) {
        return args.usage_error("-o FILE is required");
    }
    std::vector<std::string> inputs;
    if (cfg.transport == Transport::Simulated && sim.source != SimSource::Procedural) {
        inputs.push_back(sim.path);
    }
    if (std::string why; !output_allowed(out, force, inputs, why)) {
        print_error("record", why);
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
    // What was opened: if the path stops naming it (removed, or its folder), the data is lost.
    const FileIdentity opened = identify(out);
    std::string lost;
    auto last_check = std::chrono::steady_clock::now();
    const auto start = std::chrono::steady_clock::now();
    Progress progress(progress_s);
    bool was_connected = false, server_closed = false, refused = false, stopping = false;
    ReceiverEvent ev;
    RemoteEvent notice;
    auto drain_events = [&]() {
        bool closed = false;
        while (rx.poll_command_event(notice)) {
            // A server that turns us away says so (serve: "ServerFull") before closing.
            if (notice.stage == RemoteStage::Notify && !notice.message.empty()) {
                std::fprintf(stderr, "record: the server says: %s\n", terminal_safe(notice.message).c_str());
                refused |= notice.notify == "ServerFull";
            }
        }
        while (rx.poll_event(ev)) {
            const std::string message = terminal_safe(ev.message_view());
            if (ev.type == ReceiverEventType::Connected) {
                was_connected = true;
                std::fprintf(stderr, "record: connected (%s)\n", message.c_str());
            } else if (ev.type == ReceiverEventType::Disconnected) {
                std::fprintf(stderr, "record: disconnected (%s)\n", message.c_str());
                closed |= was_connected;
                server_closed |= was_connected && !stopping; // not our own stop()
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
        if (std::chrono::steady_clock::now() - last_check >= std::chrono::milliseconds(250)) {
            last_check = std::chrono::steady_clock::now();
            lost = still_there(out, opened);
            if (!lost.empty()) {
                break;
            }
        }
        if (progress.due()) {
            const ReceiverStats s = rx.stats();
            std::fprintf(stderr, "record: %.0f s, %llu frames, %llu bytes\n", elapsed,
                         static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.bytes));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    stopping = true;
    rx.stop(); // closes the capture
    output_unblocked();
    drain_events(); // a failed close is reported last
    const ReceiverStats s = rx.stats();
    // Counted as written, never by reading the file back (that took a second per 300 MB at stop).
    const uint64_t in_file = rx.capture_frames();
    if (lost.empty()) {
        lost = still_there(out, opened);
    }
    std::fprintf(stderr, "record: %llu frames, %llu bytes, %llu resyncs -> %s\n",
                 static_cast<unsigned long long>(in_file), static_cast<unsigned long long>(s.bytes),
                 static_cast<unsigned long long>(s.resyncs), out.c_str());
    if (!lost.empty()) {
        print_error("record", lost);
        return kExitError;
    }
    if (rx.capture_failed()) {
        print_error("record", "the capture is incomplete: " + std::to_string(in_file) + " of " +
                                  std::to_string(s.frames) + " frames received are in '" + out + "'");
        return kExitError;
    }
    if (in_file != s.frames) {
        print_error("record", std::to_string(s.frames) + " frames received but " + std::to_string(in_file) +
                                  " in '" + out + "'");
        return kExitError;
    }
    if (refused) {
        print_error("record", "the server refused this client: nothing was recorded");
        return kExitError;
    }
    if (s.frames == 0 && server_closed && !keep_going) {
        print_error("record", "the server closed the connection without sending a frame");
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
