// axis-mocap record: the raw stream into a capture file, with receive times per chunk.
#include "command.h"
#include "net_cli.h"

#include "core/net/receiver.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace axis::cli {

namespace {

int usage() {
    std::fprintf(stderr, "usage: axis-mocap record (HOST:PORT | --udp PORT | --sim [sim options]) -o FILE\n"
                         "                         [--frames N] [--duration S] [--keep-going]\n"
                         "  Stops after N frames, S seconds, Ctrl-C, or (TCP) when the server closes the\n"
                         "  connection, unless --keep-going (then it reconnects and keeps recording).\n");
    return 2;
}

int run_record(int argc, char** argv) {
    ReceiverConfig cfg;
    bool have_source = false, keep_going = false;
    std::string out;
    uint64_t max_frames = 0;
    double duration = 0;
    std::string error;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-o" && i + 1 < argc) {
            out = argv[++i];
        } else if (a == "--frames" && i + 1 < argc) {
            max_frames = uint64_t(std::atoll(argv[++i]));
        } else if (a == "--duration" && i + 1 < argc) {
            duration = std::atof(argv[++i]);
        } else if (a == "--keep-going") {
            keep_going = true;
        } else if (parse_live_source_option(argc, argv, i, cfg, have_source, error)) {
            if (!error.empty()) {
                std::fprintf(stderr, "axis-mocap record: %s\n", error.c_str());
                return 2;
            }
        } else {
            return usage();
        }
    }
    if (!have_source || out.empty()) {
        return usage();
    }
    cfg.capture_path = out;
    Receiver rx;
    if (!rx.start(cfg, &error)) {
        std::fprintf(stderr, "axis-mocap record: %s\n", error.c_str());
        return 1;
    }
    install_interrupt_handler();
    const auto start = std::chrono::steady_clock::now();
    bool was_connected = false;
    ReceiverEvent ev;
    while (!interrupted()) {
        bool stop = false;
        while (rx.poll_event(ev)) {
            if (ev.type == ReceiverEventType::Connected) {
                was_connected = true;
                std::fprintf(stderr, "record: connected (%s)\n", ev.message);
            } else if (ev.type == ReceiverEventType::Disconnected) {
                std::fprintf(stderr, "record: disconnected (%s)\n", ev.message);
                stop |= !keep_going && was_connected;
            } else if (ev.type == ReceiverEventType::Error) {
                std::fprintf(stderr, "record: %s\n", ev.message);
            } else if (ev.type == ReceiverEventType::AvatarAdded) {
                std::fprintf(stderr, "record: avatar %u \"%s\"\n", ev.avatar_index, ev.avatar_name.bytes);
            }
        }
        if (stop || (max_frames && rx.stats().frames >= max_frames)) {
            break;
        }
        if (duration > 0 &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration) {
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    rx.stop();
    const ReceiverStats s = rx.stats();
    std::fprintf(stderr, "record: %llu frames, %llu bytes, %llu resyncs -> %s\n",
                 static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.bytes),
                 static_cast<unsigned long long>(s.resyncs), out.c_str());
    return 0;
}

} // namespace

AXIS_CLI_COMMAND(
    record, "record",
    "record (HOST:PORT | --udp PORT | --sim) -o FILE [--frames N] [--duration S]   raw stream -> "
    "capture file",
    run_record);

} // namespace axis::cli
