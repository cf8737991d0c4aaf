// axis-mocap command: sends one remote-control command to Axis Studio (or `serve`) and prints
// every reply as a JSON line (protocol.md §14, docs/remote_control.md).
#include "command.h"
#include "net_cli.h"

#include "core/net/receiver.h"
#include "core/net/socket.h"
#include "core/remote/json.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace axis::cli {

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: axis-mocap command HOST:PORT ACTION [--avatar NAME] [--take NAME] [--manual]\n"
                 "                          [--cancel | --next] [--timeout MS] [--udp LOCAL_PORT]\n"
                 "  ACTION: zero-position, calibrate, start-capture, stop-capture, start-recording,\n"
                 "  stop-recording, resume-posture (or --raw WIRE_NAME). Prints each reply as a JSON line;\n"
                 "  exits 0 on a Result with code 0, 1 on a non-zero code, no reply or no connection.\n"
                 "  Over TCP the command goes up the BVH connection to HOST:PORT; with --udp the receiver\n"
                 "  binds LOCAL_PORT and sends datagrams to HOST:PORT.\n");
    return 2;
}

bool action_command(const std::string& action, std::string& out) {
    namespace rc = remote_command;
    static const std::pair<const char*, std::string_view> table[] = {
        {"zero-position", rc::kZeroPosition},           {"calibrate", rc::kCalibrateMotion},
        {"start-capture", rc::kStartCapture},           {"stop-capture", rc::kStopCapture},
        {"start-recording", rc::kStartRecording},       {"stop-recording", rc::kStopRecording},
        {"resume-posture", rc::kResumeOriginalPosture},
    };
    for (const auto& [name, wire] : table) {
        if (action == name) {
            out = std::string(wire);
            return true;
        }
    }
    return false;
}

void print_event(const RemoteEvent& ev) {
    std::string j = "{\"stage\":";
    json_append_string(j, to_string(ev.stage));
    if (ev.stage == RemoteStage::Notify) {
        j += ",\"notify\":";
        json_append_string(j, ev.notify);
        j += ",\"take_dir\":";
        json_append_string(j, ev.take_dir);
        j += ",\"take_name\":";
        json_append_string(j, ev.take_name);
        j += ",\"suffix\":";
        json_append_string(j, ev.suffix);
    } else {
        j += ",\"id\":";
        json_append_uint(j, ev.id);
        j += ",\"command\":";
        json_append_string(j, ev.command);
        if (ev.stage == RemoteStage::Progress) {
            j += ",\"step\":";
            json_append_string(j, ev.extra_type);
            j += ",\"poses\":[";
            for (size_t i = 0; i < ev.poses.size(); ++i) {
                j += i ? "," : "";
                json_append_string(j, ev.poses[i]);
            }
            j += "],\"pose\":";
            json_append_string(j, ev.pose);
            j += ",\"value\":";
            json_append_number(j, double(ev.value));
        } else if (ev.stage != RemoteStage::Response) {
            j += ",\"code\":";
            json_append_number(j, double(ev.code));
            j += ",\"message\":";
            // Reply text comes from the network: keep the JSON line valid whatever it holds.
            json_append_string(j, is_valid_utf8(ev.message) ? ev.message : std::string("(not UTF-8)"));
        }
        j += ",\"elapsed_ms\":";
        json_append_number(j, std::round(ev.elapsed_ms * 1000) / 1000);
    }
    j += '}';
    std::printf("%s\n", j.c_str());
    std::fflush(stdout);
}

int run_command(int argc, char** argv) {
    if (argc < 3) {
        return usage();
    }
    ReceiverConfig cfg;
    if (!parse_tcp_target(argv[1], cfg)) {
        std::fprintf(stderr, "axis-mocap command: '%s' is not HOST:PORT\n", argv[1]);
        return 2;
    }
    RemoteRequest request;
    const std::string action = argv[2];
    int first_option = 3;
    if (action == "--raw" && argc > 3) {
        request.command = argv[3];
        first_option = 4;
    } else if (!action_command(action, request.command)) {
        std::fprintf(stderr, "axis-mocap command: unknown action '%s'\n", action.c_str());
        return usage();
    }
    bool manual = false;
    std::string take, operation;
    for (int i = first_option; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
        if (a == "--avatar") {
            const char* v = value();
            if (!v) {
                return usage();
            }
            request.avatar_name = v;
        } else if (a == "--take") {
            const char* v = value();
            if (!v) {
                return usage();
            }
            take = v;
        } else if (a == "--manual") {
            manual = true;
        } else if (a == "--cancel" || a == "--next") {
            operation = a == "--cancel" ? "Cancel" : "Next";
        } else if (a == "--timeout") {
            const char* v = value();
            char* end = nullptr;
            long ms = v ? std::strtol(v, &end, 10) : 0;
            if (!v || *end || ms < 1 || ms > 3600000) {
                std::fprintf(stderr, "axis-mocap command: --timeout wants milliseconds (1 to 3600000)\n");
                return 2;
            }
            cfg.command_timeout_ms = int(ms);
        } else if (a == "--udp") {
            const char* v = value();
            char* end = nullptr;
            long port = v ? std::strtol(v, &end, 10) : -1;
            if (!v || *end || port < 0 || port > 65535) {
                std::fprintf(stderr, "axis-mocap command: --udp wants a local port\n");
                return 2;
            }
            cfg.transport = Transport::Udp;
            cfg.command_host = cfg.host;
            cfg.command_port = cfg.port;
            // Replies come back to this port; stay on loopback when Axis Studio is local.
            cfg.host = cfg.command_host.rfind("127.", 0) == 0 || cfg.command_host == "localhost" ? "127.0.0.1"
                                                                                                 : "0.0.0.0";
            cfg.port = uint16_t(port);
        } else {
            return usage();
        }
    }
    if (request.command == remote_command::kCalibrateMotion) {
        request.params.push_back({"RunModel", manual ? "Manual" : "Auto"});
        if (!operation.empty()) {
            request.params.push_back({"Operation", operation});
        }
    }
    if (!take.empty()) {
        request.params.push_back({"TakeName", take});
    }
    cfg.inactivity_timeout_ms = 0; // a command needs no stream
    Receiver rx;
    std::string error;
    if (!rx.start(cfg, &error)) {
        std::fprintf(stderr, "axis-mocap command: %s\n", error.c_str());
        return 1;
    }
    install_interrupt_handler();
    // Wait for the network thread to report the connection (UDP: its socket loop running), so the
    // command's round trip does not include the thread's start.
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(cfg.command_timeout_ms);
    bool up = false;
    std::string why = "timed out";
    while (!up && std::chrono::steady_clock::now() < deadline && !interrupted()) {
        ReceiverEvent ev;
        while (rx.poll_event(ev)) {
            if (ev.type == ReceiverEventType::Connected) {
                up = true;
            } else if (ev.type == ReceiverEventType::Error) {
                why = std::string(ev.message_view());
            }
        }
        if (!up) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
    }
    if (!up) {
        std::fprintf(stderr, "axis-mocap command: could not connect to %s: %s\n", argv[1], why.c_str());
        return 1;
    }
    const uint32_t id = rx.send_command(request);
    int status = -1;
    while (status < 0 && !interrupted()) {
        RemoteEvent ev;
        if (!rx.poll_command_event(ev)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
        }
        if (ev.stage != RemoteStage::Notify && ev.id != id) {
            continue;
        }
        print_event(ev);
        if (ev.stage == RemoteStage::Result) {
            status = ev.code == 0 ? 0 : 1;
        } else if (ev.stage == RemoteStage::NoReply || ev.stage == RemoteStage::SendFailed) {
            std::fprintf(stderr, "axis-mocap command: %s: %s\n", request.command.c_str(), ev.message.c_str());
            status = 1;
        }
    }
    // Notifications sent right after the Result still get printed.
    const auto linger = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
    while (std::chrono::steady_clock::now() < linger) {
        RemoteEvent ev;
        if (rx.poll_command_event(ev)) {
            if (ev.stage == RemoteStage::Notify) {
                print_event(ev);
            }
        } else {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
    }
    rx.stop();
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        std::fprintf(stderr, "axis-mocap command: cannot write the replies\n");
        return 1;
    }
    return status < 0 ? 1 : status;
}

} // namespace

AXIS_CLI_COMMAND(
    command, "command",
    "command HOST:PORT zero-position|calibrate|start-recording --take NAME|...   drive Axis Studio",
    run_command);

} // namespace axis::cli
