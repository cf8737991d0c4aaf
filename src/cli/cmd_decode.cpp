// axis-mocap decode FILE|-   raw captured stream in, one JSON object per decoded frame out.
#include "command.h"
#include "frame_json.h"
#include "net_cli.h"

#include "core/protocol/framer.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

namespace axis::cli {

namespace {

int run_decode(int argc, char** argv) {
    if (argc != 2 || (argv[1][0] == '-' && argv[1][1] != 0)) {
        std::fprintf(stderr, "usage: axis-mocap decode FILE   (FILE may be - for stdin)\n");
        return 2;
    }
    // The same reader as replay and csv, so capture files (per-sender chunks) decode exactly
    // like the raw stream they were recorded from.
    FileFrameReader reader;
    std::string error;
    if (!reader.open(argv[1], &error)) {
        std::fprintf(stderr, "axis-mocap decode: %s\n", error.c_str());
        return 1;
    }
    reader.set_error_log(stderr);
    auto frame = std::make_unique<AnyFrame>(); // frames are large; keep them off the stack
    std::string out;
    uint64_t per_kind[4] = {};
    double time_s = 0;
    while (reader.next(*frame, time_s)) {
        ++per_kind[int(frame->kind)];
        append_frame_json(*frame, out);
        out += '\n';
        if (out.size() > (1 << 16)) {
            std::fwrite(out.data(), 1, out.size(), stdout);
            out.clear();
        }
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    std::fflush(stdout);
    if (reader.read_failed()) {
        std::fprintf(stderr, "axis-mocap decode: error reading '%s': %s\n", argv[1], std::strerror(errno));
        return 1;
    }
    const FramerStats s = reader.stats();
    std::fprintf(stderr,
                 "decode: %llu frames (bvh %llu, bvh_string %llu, calc %llu, calc_legacy %llu), %llu bytes, "
                 "%llu resyncs, %llu bytes skipped, %llu command packets, %llu undecodable, "
                 "%zu bytes incomplete at end%s\n",
                 static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(per_kind[0]),
                 static_cast<unsigned long long>(per_kind[1]), static_cast<unsigned long long>(per_kind[2]),
                 static_cast<unsigned long long>(per_kind[3]), static_cast<unsigned long long>(s.bytes),
                 static_cast<unsigned long long>(s.resyncs), static_cast<unsigned long long>(s.bytes_skipped),
                 static_cast<unsigned long long>(s.command_packets),
                 static_cast<unsigned long long>(reader.undecodable()), reader.buffered(),
                 reader.is_capture() ? " (capture file)" : "");
    return 0;
}

} // namespace

AXIS_CLI_COMMAND(decode, "decode",
                 "decode FILE|-   raw captured stream -> one JSON object per frame (stats on stderr)",
                 run_decode);

} // namespace axis::cli
