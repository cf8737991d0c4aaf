// Simulator options of issue 15 (serve): remote-control answers (--commands, --refuse-code,
// --calibration-step, --take-dir) and generation C frames with a prop (--prop).
#pragma once

#include "args.h"

#include "core/sim/simulator_config.h"

namespace axis::cli {

void add_sim_commands_options(ArgParser& args, SimulatorConfig& sim);

} // namespace axis::cli
