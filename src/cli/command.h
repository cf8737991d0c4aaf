// Sub-commands of axis-mocap register themselves, so each lives in its own file.
#pragma once

#include <string_view>
#include <vector>

namespace axis::cli {

using CommandFn = int (*)(int argc, char** argv); // argv[0] is the sub-command name

struct Command {
    std::string_view name;
    std::string_view usage; // one line, shown by `axis-mocap help`
    CommandFn run;
};

std::vector<Command>& commands();

struct RegisterCommand {
    RegisterCommand(std::string_view name, std::string_view usage, CommandFn run) {
        commands().push_back({name, usage, run});
    }
};

} // namespace axis::cli

#define AXIS_CLI_COMMAND(ident, name, usage, fn)                                                             \
    static ::axis::cli::RegisterCommand ident##_registration(name, usage, fn)
