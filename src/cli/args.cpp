#include "args.h"

#include "core/version.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace axis::cli {

namespace {
std::string quoted(std::string_view text) {
    return "'" + std::string(text) + "'";
}
std::vector<std::string> split_names(const std::string& names) {
    std::vector<std::string> out;
    size_t start = 0;
    for (;;) {
        size_t comma = names.find(',', start);
        out.push_back(names.substr(start, comma - start));
        if (comma == std::string::npos) {
            return out;
        }
        start = comma + 1;
    }
}
} // namespace

bool parse_integer(std::string_view text, int64_t lo, int64_t hi, int64_t& out, std::string& why) {
    size_t i = 0;
    bool negative = false;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) {
        negative = text[i] == '-';
        ++i;
    }
    if (i == text.size()) {
        why = quoted(text) + " is not a whole number";
        return false;
    }
    // Accumulated as a negative number, so INT64_MIN parses too.
    int64_t v = 0;
    for (; i < text.size(); ++i) {
        if (text[i] < '0' || text[i] > '9') {
            why = quoted(text) + " is not a whole number";
            return false;
        }
        const int digit = text[i] - '0';
        if (v < (INT64_MIN + digit) / 10) {
            why = quoted(text) + " is out of range (" + std::to_string(lo) + ".." + std::to_string(hi) + ")";
            return false;
        }
        v = v * 10 - digit;
    }
    if (!negative) {
        if (v == INT64_MIN) {
            why = quoted(text) + " is out of range (" + std::to_string(lo) + ".." + std::to_string(hi) + ")";
            return false;
        }
        v = -v;
    }
    if (v < lo || v > hi) {
        why = quoted(text) + " is out of range (" + std::to_string(lo) + ".." + std::to_string(hi) + ")";
        return false;
    }
    out = v;
    return true;
}

bool parse_number(std::string_view text, double lo, double hi, double& out, std::string& why) {
    // Only plain decimal notation: strtod would also take "nan", "inf" and hexadecimal.
    bool digits = false;
    for (char c : text) {
        const bool ok = (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E';
        if (!ok) {
            digits = false;
            break;
        }
        digits |= c >= '0' && c <= '9';
    }
    const std::string copy(text);
    char* end = nullptr;
    errno = 0;
    const double v = digits ? std::strtod(copy.c_str(), &end) : 0;
    if (!digits || end != copy.c_str() + copy.size() || !std::isfinite(v) || errno == ERANGE) {
        why = quoted(text) + " is not a number";
        return false;
    }
    if (v < lo || v > hi) {
        char range[64];
        std::snprintf(range, sizeof range, " is out of range (%g..%g)", lo, hi);
        why = quoted(text) + range;
        return false;
    }
    out = v;
    return true;
}

ArgParser::ArgParser(std::string command, std::string synopsis, std::string about)
    : command_(std::move(command)), synopsis_(std::move(synopsis)), about_(std::move(about)) {}

void ArgParser::add(std::string names, std::string metavar, std::string help, Handler handler) {
    specs_.push_back(Spec{split_names(names), std::move(metavar), std::move(help), std::move(handler)});
}

void ArgParser::flag(std::string names, std::string help, bool& out) {
    add(std::move(names), "", std::move(help), [&out](const std::string&, std::string&) {
        out = true;
        return true;
    });
}

void ArgParser::text(std::string names, std::string metavar, std::string help, std::string& out) {
    add(std::move(names), std::move(metavar), std::move(help),
        [&out](const std::string& v, std::string& why) {
            if (v.empty()) {
                why = "wants a non-empty value";
                return false;
            }
            out = v;
            return true;
        });
}

void ArgParser::number(std::string names, std::string metavar, std::string help, double lo, double hi,
                       double& out) {
    add(std::move(names), std::move(metavar), std::move(help),
        [lo, hi, &out](const std::string& v, std::string& why) { return parse_number(v, lo, hi, out, why); });
}

void ArgParser::port(std::string names, std::string help, uint16_t& out, bool allow_zero) {
    add(std::move(names), "PORT", std::move(help),
        [allow_zero, &out](const std::string& v, std::string& why) {
            int64_t n = 0;
            if (!parse_integer(v, allow_zero ? 0 : 1, 65535, n, why)) {
                why = quoted(v) + " is not a port number (" + (allow_zero ? "0" : "1") + "..65535)";
                return false;
            }
            out = uint16_t(n);
            return true;
        });
}

void ArgParser::choice(std::string names, std::string help, std::vector<std::string> choices, int& out) {
    std::string list;
    for (const std::string& c : choices) {
        list += (list.empty() ? "" : "|") + c;
    }
    add(std::move(names), list, std::move(help),
        [choices = std::move(choices), list, &out](const std::string& v, std::string& why) {
            for (size_t i = 0; i < choices.size(); ++i) {
                if (v == choices[i]) {
                    out = int(i);
                    return true;
                }
            }
            why = quoted(v) + " is not one of " + list;
            return false;
        });
}

void ArgParser::positional(std::string metavar, std::string help, Handler handler) {
    positional_metavar_ = std::move(metavar);
    positional_help_ = std::move(help);
    positional_ = std::move(handler);
}

void ArgParser::single_positional(std::string metavar, std::string help, std::string& out) {
    positional(metavar, std::move(help), [metavar, &out](const std::string& v, std::string& why) {
        if (!out.empty()) {
            why = "only one " + metavar + " ('" + v + "')";
            return false;
        }
        out = v;
        return true;
    });
}

ArgParser::Spec* ArgParser::find(std::string_view name) {
    for (Spec& s : specs_) {
        for (const std::string& n : s.names) {
            if (n == name) {
                return &s;
            }
        }
    }
    return nullptr;
}

bool ArgParser::given(std::string_view name) const {
    for (const Spec& s : specs_) {
        for (const std::string& n : s.names) {
            if (n == name) {
                return s.seen;
            }
        }
    }
    return false;
}

int ArgParser::usage_error(const std::string& message) const {
    print_error(command_, message);
    std::fprintf(stderr, "(see axis-mocap %s --help)\n", command_.c_str());
    return kExitUsage;
}

int ArgParser::parse(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            print_help(stdout);
            return std::fflush(stdout) == 0 && !std::ferror(stdout) ? kExitOk : kExitError;
        }
        if (arg == "--version") {
            std::printf("axis-mocap %s\n", AXIS_MOCAP_VERSION);
            return std::fflush(stdout) == 0 && !std::ferror(stdout) ? kExitOk : kExitError;
        }
        if (arg.size() > 1 && arg[0] == '-') {
            // "--name=value" or "--name value".
            const size_t eq = arg.rfind("--", 0) == 0 ? arg.find('=') : std::string::npos;
            const std::string name = arg.substr(0, eq);
            Spec* spec = find(name);
            if (!spec) {
                return usage_error("unknown option " + quoted(name));
            }
            if (spec->seen) {
                // The last one winning would silently drop what the user typed first.
                return usage_error(name + " given twice");
            }
            std::string value, why;
            if (!spec->metavar.empty()) {
                if (eq != std::string::npos) {
                    value = arg.substr(eq + 1);
                } else if (i + 1 < argc) {
                    value = argv[++i];
                } else {
                    return usage_error(name + " needs a value (" + spec->metavar + ")");
                }
            } else if (eq != std::string::npos) {
                return usage_error(name + " takes no value");
            }
            if (!spec->handler(value, why)) {
                return usage_error(name + ": " + why);
            }
            spec->seen = true;
            continue;
        }
        std::string why;
        if (!positional_) {
            return usage_error("unexpected argument " + quoted(arg));
        }
        if (!positional_(arg, why)) {
            return usage_error(why.empty() ? "unexpected argument " + quoted(arg) : why);
        }
    }
    return -1;
}

void ArgParser::print_help(std::FILE* out) const {
    std::fprintf(out, "usage: axis-mocap %s %s\n\n%s\n", command_.c_str(), synopsis_.c_str(), about_.c_str());
    if (!positional_metavar_.empty()) {
        std::fprintf(out, "\n  %-30s %s\n", positional_metavar_.c_str(), positional_help_.c_str());
    }
    std::fprintf(out, "\noptions:\n");
    for (const Spec& s : specs_) {
        std::string left;
        for (const std::string& n : s.names) {
            left += (left.empty() ? "" : ", ") + n;
        }
        if (!s.metavar.empty()) {
            left += " " + s.metavar;
        }
        std::fprintf(out, "  %-30s %s\n", left.c_str(), s.help.c_str());
    }
    std::fprintf(out, "  %-30s %s\n  %-30s %s\n", "-h, --help", "this help", "--version", "the version");
}

void print_error(std::string_view command, const std::string& message) {
    std::fprintf(stderr, "axis-mocap %.*s: %s\n", int(command.size()), command.data(), message.c_str());
}

} // namespace axis::cli
