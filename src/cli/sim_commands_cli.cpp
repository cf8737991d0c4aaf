#include "sim_commands_cli.h"

#include <cstdlib>

namespace axis::cli {

const char* const kSimCommandsUsage =
    "[--commands answer|refuse|silent] [--refuse-code N] [--calibration-step MS] [--take-dir DIR] [--prop]";

bool parse_sim_commands_option(int argc, char** argv, int& i, SimulatorConfig& sim, std::string& error) {
    const std::string a = argv[i];
    if (a == "--prop") {
        sim.prop = true;
        return true;
    }
    SimCommandsConfig& cfg = sim.commands;
    if (a != "--commands" && a != "--refuse-code" && a != "--calibration-step" && a != "--take-dir") {
        return false;
    }
    if (i + 1 >= argc) {
        error = a + " needs a value";
        return true;
    }
    const std::string v = argv[++i];
    auto integer = [&](long lo, long hi, long& out) {
        char* end = nullptr;
        out = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end || out < lo || out > hi) {
            error = a + " wants an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
            return false;
        }
        return true;
    };
    long n = 0;
    if (a == "--commands") {
        if (!parse_sim_command_mode(v, cfg.mode)) {
            error = "--commands wants answer, refuse or silent";
        }
    } else if (a == "--refuse-code") {
        if (integer(1, 0x7FFFFFFF, n)) {
            cfg.refuse_code = uint32_t(n);
        }
    } else if (a == "--calibration-step") {
        if (integer(1, 60000, n)) {
            cfg.step_ms = int(n);
        }
    } else {
        cfg.take_dir = v;
    }
    return true;
}

} // namespace axis::cli
