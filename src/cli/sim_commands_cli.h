// Simulator options for remote-control answers (serve): --commands, --refuse-code,
// --calibration-step, --take-dir.
#pragma once

#include "core/sim/sim_commands_config.h"

#include <string>

namespace axis::cli {

// Like parse_sim_option: false if argv[i] is not one of these; `error` set on a bad value.
bool parse_sim_commands_option(int argc, char** argv, int& i, SimCommandsConfig& cfg, std::string& error);
extern const char* const kSimCommandsUsage;

} // namespace axis::cli
