// What the built-in Axis Studio simulator sends: packet kind, rate, avatars and motion source.
#pragma once

#include "core/protocol/avatar_limit.h"
#include "core/protocol/rotation_order.h"
#include "core/sim/sim_commands_config.h"

#include <cstdint>
#include <string>
#include <vector>

namespace axis {

// The bounds of rate_hz and avatar_count, set here once: Simulator::open refuses values beyond
// them, and the Godot receiver's simulator_* properties and the CLI's --rate / --avatars use them.
// Up to 10 kHz, about 40 times Axis Studio's fastest broadcast (240 Hz): `serve --rate` is also
// a stress test of a receiver (tests/e2e/test_serve_takes.py drives a server behind schedule with
// it). A stalled reader's record window (5 s) stays bounded in bytes (RecordQueue::kMaxBytes).
// Avatars: as many as a receiver holds (core/protocol/avatar_limit.h).
constexpr int kMinSimRateHz = 1;
constexpr int kMaxSimRateHz = 10000;
constexpr int kMaxSimAvatars = kMaxAvatars;

enum class SimPacketKind : uint8_t {
    BvhB,   // binary BVH, header generation B, version 1.1.0.1 (Axis Studio)
    BvhA,   // binary BVH, header generation A, version 1.0.0.3 (old Axis Neuron)
    String, // "<index> <name> v0 ... vN ||\r\n"
    Calc,   // Axis Studio calculation data, category 1, mask 0xFE
};

enum class SimSource : uint8_t {
    Procedural, // built-in walk on a circle, 59-bone Axis Studio skeleton
    BvhFile,    // motion rows of an Axis Studio / Axis Neuron .bvh file, looped
    Capture,    // a capture file as CaptureSource plays it (capture_source.h), looped
};

struct SimulatorConfig {
    SimPacketKind kind = SimPacketKind::BvhB;
    // Also send a Calc frame after each avatar's BVH frame, as Axis Studio does with both
    // broadcasts on one connection. Ignored when `kind` is Calc already.
    bool with_calc = false;
    int rate_hz = 60;     // Axis Studio: 60, 90, 120 or 240 (kMinSimRateHz..kMaxSimRateHz works)
    int avatar_count = 1; // 1..kMaxSimAvatars
    std::vector<std::string> avatar_names; // missing names default to "chr00", "chr01", ...
    RotationOrder rotation_order = kDefaultRotationOrder;
    bool with_disp = true;
    bool with_ref = false;
    SimSource source = SimSource::Procedural;
    std::string path; // the .bvh or capture file for those sources
    bool loop = true; // restart file sources at their end; false: the simulator ends
    // Capture source: the timing scale (2 = twice as fast), or every chunk due at once.
    double capture_speed = 1;
    bool capture_fast = false;
    uint32_t first_frame_index = 0;
    SimCommandsConfig commands; // how remote-control commands are answered (sim_commands.h)
    // Binary BVH only: generation C frames (2.1.0.4) with a prop in the right hand and foot
    // grounding (sim_prop.h).
    bool prop = false;
};

// Parses "bvh", "bvh-a", "string", "calc".
bool parse_sim_packet_kind(const std::string& text, SimPacketKind& out);
// Parses one kind or a BVH kind plus Calc ("bvh+calc", "string+calc", "bvh-a+calc") into
// config.kind and config.with_calc.
bool parse_sim_packets(const std::string& text, SimulatorConfig& config);

} // namespace axis
