#include "args.h"
#include "command.h"

#include "core/version.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#else
#include <csignal>
#endif

namespace axis::cli {
std::vector<Command>& commands() {
    static std::vector<Command> all;
    return all;
}
} // namespace axis::cli

static int usage(FILE* out) {
    auto& all = axis::cli::commands();
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    std::fprintf(out, "usage: axis-mocap <command> [options]\n\ncommands:\n");
    for (const auto& c : all) {
        std::fprintf(out, "  %.*s\n", int(c.usage.size()), c.usage.data());
    }
    std::fprintf(out, "\n`axis-mocap <command> --help` describes each; --version prints the version.\n");
    return out == stdout ? axis::cli::kExitOk : axis::cli::kExitUsage;
}

int main(int argc, char** argv) {
#ifdef _WIN32
    // Captures go through stdin (`decode -`) and stdout (`replay --raw -`) as raw bytes, and the
    // JSON/CSV output is the same bytes as on Linux: no CRLF translation, no ^Z end of file.
    _setmode(_fileno(stdin), _O_BINARY);
    _setmode(_fileno(stdout), _O_BINARY);
#else
    // A reader that goes away (`| head`, a FIFO's reader) makes writes fail with EPIPE, which
    // every command checks and reports, instead of killing the process without a word (rc 141).
    std::signal(SIGPIPE, SIG_IGN);
#endif
    if (argc < 2) {
        return usage(stderr);
    }
    if (!std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        return usage(stdout);
    }
    if (!std::strcmp(argv[1], "--version")) {
        std::printf("axis-mocap %s\n", AXIS_MOCAP_VERSION);
        return std::fflush(stdout) == 0 ? axis::cli::kExitOk : axis::cli::kExitError;
    }
    for (const auto& c : axis::cli::commands()) {
        if (c.name == argv[1]) {
            return c.run(argc - 1, argv + 1);
        }
    }
    std::fprintf(stderr, "axis-mocap: unknown command '%s'\n", argv[1]);
    return usage(stderr);
}
