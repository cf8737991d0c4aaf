#include "sim_commands_cli.h"

namespace axis::cli {

void add_sim_commands_options(ArgParser& args, SimulatorConfig& sim) {
    SimCommandsConfig& cfg = sim.commands;
    args.add("--commands", "answer|refuse|silent", "how the simulator answers remote-control commands",
             [&cfg](const std::string& v, std::string& why) {
                 if (!parse_sim_command_mode(v, cfg.mode)) {
                     why = "wants answer, refuse or silent";
                     return false;
                 }
                 return true;
             });
    args.integer("--refuse-code", "N", "the Result code of refused commands", 1, 0x7FFFFFFF, cfg.refuse_code);
    args.integer("--calibration-step", "MS", "time between calibration progress messages", 1, 60000,
                 cfg.step_ms);
    args.text("--take-dir", "DIR", "where StartRecored/StopRecored write the take's capture", cfg.take_dir);
    args.flag("--prop", "generation C frames with a prop (a stick in the right hand) and grounding",
              sim.prop);
}

} // namespace axis::cli
