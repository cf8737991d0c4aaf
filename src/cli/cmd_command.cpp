// axis-mocap command: sends one remote-control command to Axis Studio (or `serve`) and prints
// every reply as a JSON line (protocol.md §14, docs/remote_control.md).
#include "command.h"
#include "net_cli.h"
#include "terminal_text.h"

#include "core/net/receiver.h"
#include "core/net/socket.h"
#include "core/remote/json.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

namespace axis::cli {

namespace {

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
    ReceiverConfig cfg;
    RemoteRequest request;
    std::string target, action, raw, take, operation;
    bool manual = false;
    uint16_t udp_port = 0;
    ArgParser args(
        "command", "HOST:PORT (ACTION | --raw WIRE_NAME) [options]",
        "Sends one remote-control command to Axis Studio (or `serve`) and prints each reply as a JSON\n"
        "line. Exits 0 on a Result with code 0, 1 on a non-zero code, no reply or no connection.\n"
        "Over TCP the command goes up the BVH connection to HOST:PORT; with --udp PORT it binds that\n"
        "local port and sends datagrams to HOST:PORT.");
    args.positional("HOST:PORT ACTION",
                    "ACTION: zero-position, calibrate, start-capture, stop-capture, start-recording, "
                    "stop-recording, resume-posture",
                    [&](const std::string& v, std::string& why) {
                        if (target.empty()) {
                            if (!parse_tcp_target(v, cfg)) {
                                why = "'" + v + "' is not HOST:PORT (port 1..65535)";
                                return false;
                            }
                            target = v;
                        } else if (action.empty()) {
                            if (!action_command(v, request.command)) {
                                why = "unknown action '" + v + "'";
                                return false;
                            }
                            action = v;
                        } else {
                            why = "only one ACTION ('" + v + "')";
                            return false;
                        }
                        return true;
                    });
    args.text("--raw", "WIRE_NAME", "a command not listed, by its wire name, instead of ACTION", raw);
    args.text("--avatar", "NAME", "the avatar the command is for", request.avatar_name);
    args.text("--take", "NAME", "start-recording: the take's name", take);
    args.flag("--manual", "calibrate: manual rather than automatic", manual);
    args.add("--cancel", "", "calibrate: cancel the running calibration",
             [&](const std::string&, std::string&) {
                 operation = "Cancel";
                 return true;
             });
    args.add("--next", "", "calibrate: go on to the next pose", [&](const std::string&, std::string&) {
        operation = "Next";
        return true;
    });
    args.integer("--timeout", "MS",
                 "the \"no reply\" time in milliseconds (" + std::to_string(kMinCommandTimeoutMs) + ".." +
                     std::to_string(kMaxCommandTimeoutMs) + ")",
                 kMinCommandTimeoutMs, kMaxCommandTimeoutMs, cfg.command_timeout_ms);
    args.port("--udp", "over UDP: receive the replies on this local port (0: any free port)", udp_port, true);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    if (target.empty()) {
        return args.usage_error("no HOST:PORT");
    }
    if (action.empty() == raw.empty()) {
        return args.usage_error(action.empty() ? "no ACTION (or --raw WIRE_NAME)"
                                               : "give ACTION or --raw, not both");
    }
    if (!raw.empty()) {
        request.command = raw;
    }
    if (args.given("--udp")) {
        cfg.transport = Transport::Udp;
        cfg.command_host = cfg.host;
        cfg.command_port = cfg.port;
        // Replies come back to this port; stay on loopback when Axis Studio is local.
        const bool v6 = cfg.command_host.find(':') != std::string::npos;
        const bool local = cfg.command_host.rfind("127.", 0) == 0 || cfg.command_host == "localhost" ||
                           cfg.command_host == "::1";
        cfg.host = v6 ? (local ? "::1" : "::") : (local ? "127.0.0.1" : "0.0.0.0");
        cfg.port = udp_port;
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
        print_error("command", error);
        return kExitError;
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
        print_error("command", "could not connect to " + target + ": " + terminal_safe(why));
        return kExitError;
    }
    const uint32_t id = rx.send_command(request);
    int status = -1;
    // The tracker times a request out when nothing is heard for --timeout; this deadline backs
    // it up, so the command ends even if its final event were lost.
    const auto grace = std::chrono::milliseconds(cfg.command_timeout_ms + 1000);
    auto last_heard = std::chrono::steady_clock::now();
    while (status < 0 && !interrupted()) {
        RemoteEvent ev;
        if (!rx.poll_command_event(ev)) {
            if (std::chrono::steady_clock::now() - last_heard > grace) {
                print_error("command", terminal_safe(request.command) + ": no final reply within " +
                                           std::to_string(cfg.command_timeout_ms) + " ms");
                status = 1;
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
        }
        if (ev.stage != RemoteStage::Notify && ev.id != id) {
            continue;
        }
        if (ev.stage != RemoteStage::Notify) {
            last_heard = std::chrono::steady_clock::now();
        }
        print_event(ev);
        if (ev.stage == RemoteStage::Result) {
            status = ev.code == 0 ? 0 : 1;
        } else if (ev.stage == RemoteStage::NoReply || ev.stage == RemoteStage::SendFailed) {
            // The message may come from the network: escaped for the terminal.
            print_error("command", terminal_safe(request.command) + ": " + terminal_safe(ev.message));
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
    const RemoteStats stats = rx.command_stats();
    if (stats.notifies_dropped > 0 || stats.replies_dropped > 0) {
        // Never silent: the lines that could not be kept are counted.
        std::fprintf(stderr,
                     "command: warning: %llu notification(s) and %llu reply step(s) dropped (queue full)\n",
                     static_cast<unsigned long long>(stats.notifies_dropped),
                     static_cast<unsigned long long>(stats.replies_dropped));
    }
    rx.stop();
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        print_error("command", "cannot write the replies");
        return kExitError;
    }
    return status < 0 ? 1 : status;
}

} // namespace

AXIS_CLI_COMMAND(
    command, "command",
    "command HOST:PORT zero-position|calibrate|start-recording --take NAME|...   drive Axis Studio",
    run_command);

} // namespace axis::cli
