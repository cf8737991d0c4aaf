// Simulator options of issue 15 (serve): remote-control answers (--commands, --refuse-code,
// --calibration-step, --take-dir) and generation C frames with a prop (--prop).
#pragma once

#include "core/sim/simulator_config.h"

#include <string>

namespace axis::cli {

// Like parse_sim_option: false if argv[i] is not one of these; `error` set on a bad value.
bool parse_sim_commands_option(int argc, char** argv, int& i, SimulatorConfig& sim, std::string& error);
extern const char* const kSimCommandsUsage;

} // namespace axis::cli
