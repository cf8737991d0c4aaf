// axis-mocap dump: live per-avatar statistics and a few joint values, once a second.
#include "command.h"
#include "net_cli.h"
#include "terminal_text.h"

#include "core/net/receiver.h"
#include "core/protocol/bone_table.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

namespace axis::cli {

namespace {

// "60.0 fps, 120 frames, 0 missing, jitter 0.120 ms": one stream of the avatar (motion or Calc).
std::string stream_text(const StreamStats& s) {
    char text[128];
    std::snprintf(text, sizeof text, "%.1f fps, %llu frames, %llu missing, jitter %.3f ms", s.fps,
                  static_cast<unsigned long long>(s.frames),
                  static_cast<unsigned long long>(s.frames_missing), s.jitter_ms);
    return text;
}

void print_avatar(const Receiver& rx, const AvatarInfo& a, RotationOrder order, BvhFrame& bvh,
                  CalcFrame& calc, LegacyCalcFrame& legacy) {
    const AvatarStats& s = a.stats;
    // The motion (BVH) figures first and unprefixed, then the Calc ones after "calc": an avatar
    // sending both at 60 Hz reads 60 fps twice, never 120.
    std::string kinds, streams;
    if (s.motion.frames > 0 || s.calc.frames == 0) {
        kinds = std::string(to_string(s.motion.kind));
        streams = stream_text(s.motion);
    }
    if (s.calc.frames > 0) {
        kinds += (kinds.empty() ? "" : "+") + std::string(to_string(s.calc.kind));
        streams += (streams.empty() ? "calc " : "; calc ") + stream_text(s.calc);
    }
    std::printf("avatar %u \"%s\" %s %s: %s; %llu bytes, %llu resyncs, last %.0f ms ago\n", a.avatar_index,
                terminal_safe(a.name.view()).c_str(), kinds.c_str(), a.active ? "active" : "LOST",
                streams.c_str(), static_cast<unsigned long long>(s.bytes),
                static_cast<unsigned long long>(s.resyncs), double(monotonic_ns() - s.last_receive_ns) / 1e6);
    if (rx.latest_bvh(a.avatar_index, bvh)) {
        const int hand = find_bone(SkeletonKind::AxisStudio, "RightHand");
        glm::vec3 p = bvh.position(0), e = bvh.euler(0), h = bvh.euler(hand);
        std::printf("  frame %u  Hips pos %.2f %.2f %.2f cm  Hips rot(%s) %.2f %.2f %.2f  RightHand rot %.2f "
                    "%.2f %.2f\n",
                    bvh.frame_index, p.x, p.y, p.z, std::string(to_string(order)).c_str(), e.x, e.y, e.z, h.x,
                    h.y, h.z);
    }
    if (rx.latest_calc(a.avatar_index, calc) && calc.body_count > 0) {
        const CalcBodyPart& hips = calc.parts[0];
        std::printf(
            "  frame %u  Hips Joint-Posi %.3f %.3f %.3f m  Sensor-Acce %.3f %.3f %.3f  Bone-Quat %.4f %.4f "
            "%.4f %.4f\n",
            calc.frame_index, hips.position.x, hips.position.y, hips.position.z, hips.accel.x, hips.accel.y,
            hips.accel.z, hips.bone_quat.x, hips.bone_quat.y, hips.bone_quat.z, hips.bone_quat.w);
    }
    if (rx.latest_calc_legacy(a.avatar_index, legacy) && legacy.bone_count > 0) {
        const LegacyCalcBone& hips = legacy.bones[0];
        std::printf("  frame %u  Hips position %.3f %.3f %.3f  quat(wxyz) %.4f %.4f %.4f %.4f\n",
                    legacy.frame_index, hips.position.x, hips.position.y, hips.position.z, hips.quat_wxyz.x,
                    hips.quat_wxyz.y, hips.quat_wxyz.z, hips.quat_wxyz.w);
    }
}

int run_dump(int argc, char** argv) {
    ReceiverConfig cfg;
    SimulatorConfig sim; // --sim: what cfg.source opens
    bool have_source = false;
    double duration = 0;
    RotationOrder order = kDefaultRotationOrder;
    ArgParser args("dump", "(HOST:PORT | --udp PORT | --sim [options]) [--duration S] [--order YXZ]",
                   "Live statistics per avatar and a few joint values, once a second, on stdout.");
    add_tcp_target(args, cfg, have_source);
    add_duration_option(args, duration);
    add_order_option(args, "Euler order of the printed rotations (with --sim: the simulated order)",
                     {&order, &sim.rotation_order});
    add_live_source_options(args, cfg, sim, have_source, true, false);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    if (!have_source) {
        return args.usage_error("no source: give HOST:PORT, --udp PORT or --sim");
    }
    Receiver rx;
    std::string error;
    if (!rx.start(cfg, &error)) {
        print_error("dump", error);
        return kExitError;
    }
    install_interrupt_handler();
    auto bvh = std::make_unique<BvhFrame>();
    auto calc = std::make_unique<CalcFrame>();
    auto legacy = std::make_unique<LegacyCalcFrame>();
    std::vector<AvatarInfo> avatars;
    ReceiverEvent ev;
    const auto start = std::chrono::steady_clock::now();
    auto next_print = start + std::chrono::seconds(1);
    while (!interrupted() && !std::ferror(stdout)) {
        while (rx.poll_event(ev)) {
            std::printf("event %s", std::string(to_string(ev.type)).c_str());
            if (ev.type == ReceiverEventType::AvatarAdded || ev.type == ReceiverEventType::AvatarLost) {
                std::printf(" %u \"%s\"", ev.avatar_index, terminal_safe(ev.avatar_name.view()).c_str());
            }
            if (ev.message[0]) {
                std::printf(": %s", terminal_safe(ev.message_view()).c_str());
            }
            std::printf("\n");
        }
        const auto now = std::chrono::steady_clock::now();
        if (now >= next_print) {
            next_print += std::chrono::seconds(1);
            const ReceiverStats s = rx.stats();
            std::printf(
                "--- %.0f s: %s, %llu frames, %llu bytes, %llu resyncs, %llu bytes skipped, receive thread "
                "%.1f ms CPU\n",
                std::chrono::duration<double>(now - start).count(),
                rx.connected() ? "connected" : "not connected", static_cast<unsigned long long>(s.frames),
                static_cast<unsigned long long>(s.bytes), static_cast<unsigned long long>(s.resyncs),
                static_cast<unsigned long long>(s.bytes_skipped), double(s.thread_cpu_ns) / 1e6);
            rx.avatars(avatars);
            for (const AvatarInfo& a : avatars) {
                print_avatar(rx, a, order, *bvh, *calc, *legacy);
            }
            std::fflush(stdout);
        }
        if (duration > 0 && std::chrono::duration<double>(now - start).count() >= duration) {
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    rx.stop();
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        print_error("dump", "cannot write the output");
        return kExitError;
    }
    return kExitOk;
}

} // namespace

AXIS_CLI_COMMAND(dump, "dump", "dump (HOST:PORT | --udp PORT | --sim) [--duration S]   live per-avatar stats",
                 run_dump);

} // namespace axis::cli
