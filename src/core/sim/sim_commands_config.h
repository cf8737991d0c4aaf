// How the simulator answers remote-control commands (sim_commands.h). Plain data.
#pragma once

#include <cstdint>
#include <string>

namespace axis {

enum class SimCommandMode : uint8_t {
    Answer, // like Axis Studio: Response, then (Progress...) Result with code 0
    Refuse, // Response, then Result with refuse_code and a message
    Silent, // no reply at all (tests the client's timeout)
};

// Parses "answer", "refuse", "silent".
bool parse_sim_command_mode(const std::string& text, SimCommandMode& out);

struct SimCommandsConfig {
    SimCommandMode mode = SimCommandMode::Answer;
    uint32_t refuse_code = 1;
    int step_ms = 100;    // calibration: time between its progress messages
    std::string take_dir; // StartRecored writes <take_dir>/<TakeName>.axcap ("" = current folder)
};

} // namespace axis
