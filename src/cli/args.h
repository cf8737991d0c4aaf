// The one command-line parser of axis-mocap: every sub-command declares its options here, so
// they are all parsed (and refused) the same way and `--help` is generated from the same table.
// Values are checked strictly: a number must be all digits and in range, a choice one of its
// names; errors name the option. Plain C++17, no dependency (the CLI also builds for Windows).
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace axis::cli {

// Exit statuses shared by every command (docs/cli.md).
constexpr int kExitOk = 0;
constexpr int kExitError = 1;   // cannot open, read or write; a lost connection; lost frames
constexpr int kExitUsage = 2;   // bad command line
constexpr int kExitDamaged = 3; // the input was damaged: what could be read was, the rest skipped
constexpr int kExitInterrupted = 130;

// Strict number parsing: false with a reason ("'abc' is not a whole number") otherwise.
bool parse_integer(std::string_view text, int64_t lo, int64_t hi, int64_t& out, std::string& why);
// Finite decimal numbers only (no nan, no inf).
bool parse_number(std::string_view text, double lo, double hi, double& out, std::string& why);

class ArgParser {
  public:
    // Called with the option's value (empty for flags); false with a reason in `why`.
    using Handler = std::function<bool(const std::string& value, std::string& why)>;

    // `command` as typed ("record"), `synopsis` the usage line after it, `about` a paragraph.
    ArgParser(std::string command, std::string synopsis, std::string about);

    // `names`: "--frames" or "-o,--output". `metavar` empty: a flag without a value.
    void add(std::string names, std::string metavar, std::string help, Handler handler);
    void flag(std::string names, std::string help, bool& out);
    void text(std::string names, std::string metavar, std::string help, std::string& out);
    template <class Int>
    void integer(std::string names, std::string metavar, std::string help, int64_t lo, int64_t hi, Int& out) {
        add(std::move(names), std::move(metavar), std::move(help),
            [lo, hi, &out](const std::string& v, std::string& why) {
                int64_t n = 0;
                if (!parse_integer(v, lo, hi, n, why)) {
                    return false;
                }
                out = Int(n);
                return true;
            });
    }
    void number(std::string names, std::string metavar, std::string help, double lo, double hi, double& out);
    // A port number; 0 ("any free port") only when allow_zero.
    void port(std::string names, std::string help, uint16_t& out, bool allow_zero);
    // One of `choices`; its index goes to `out`.
    void choice(std::string names, std::string help, std::vector<std::string> choices, int& out);
    // Arguments that are not options, in order (the handler decides how many it takes).
    void positional(std::string metavar, std::string help, Handler handler);
    // Exactly one such argument at most, into `out`.
    void single_positional(std::string metavar, std::string help, std::string& out);

    // Parses argv[1..argc) (argv[0] is the sub-command). Returns -1 to go on, or the exit status
    // to return: kExitOk after --help / --version, kExitUsage after an error (told on stderr).
    int parse(int argc, char** argv);
    // True when the option (any of its names) was given.
    bool given(std::string_view name) const;
    // Reports a usage error found after parse() (e.g. a missing required option): kExitUsage.
    int usage_error(const std::string& message) const;
    void print_help(std::FILE* out) const;
    const std::string& command() const { return command_; }

  private:
    struct Spec {
        std::vector<std::string> names;
        std::string metavar, help;
        Handler handler;
        bool seen = false;
    };
    Spec* find(std::string_view name);

    std::string command_, synopsis_, about_;
    std::vector<Spec> specs_;
    std::string positional_metavar_, positional_help_;
    Handler positional_;
};

// Prints "axis-mocap <command>: <message>" on stderr.
void print_error(std::string_view command, const std::string& message);

} // namespace axis::cli
