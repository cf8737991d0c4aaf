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
    std::string path;
    ArgParser args(
        "decode", "FILE|-",
        "Decodes a raw stream or a capture file: one JSON object per frame on stdout (the contract\n"
        "is docs/cli.md), a summary on stderr.");
    args.single_positional("FILE", "a capture or raw stream file, a pipe or FIFO; - for stdin", path);
    if (int rc = args.parse(argc, argv); rc >= 0) {
        return rc;
    }
    if (path.empty()) {
        return args.usage_error("FILE is required (- for stdin)");
    }
    // The same reader as replay and csv, so capture files (per-sender chunks) decode exactly
    // like the raw stream they were recorded from.
    FileFrameReader reader;
    std::string error;
    if (!reader.open(path, &error)) {
        print_error("decode", error);
        return kExitError;
    }
    reader.set_error_log(stderr);
    auto frame = std::make_unique<AnyFrame>(); // frames are large; keep them off the stack
    std::string out;
    uint64_t per_kind[4] = {};
    double time_s = 0;
    bool write_ok = true;
    while (write_ok && reader.next(*frame, time_s)) {
        ++per_kind[int(frame->kind)];
        append_frame_json(*frame, out);
        out += '\n';
        if (out.size() > (1 << 16)) {
            write_ok = std::fwrite(out.data(), 1, out.size(), stdout) == out.size();
            out.clear();
        }
    }
    write_ok = write_ok && std::fwrite(out.data(), 1, out.size(), stdout) == out.size();
    if (!write_ok || std::fflush(stdout) != 0 || std::ferror(stdout)) {
        print_error("decode", std::string("cannot write the output: ") + std::strerror(errno));
        return kExitError;
    }
    if (reader.read_failed()) {
        print_error("decode", "error reading '" + path + "': " + reader.error());
        return kExitError;
    }
    const FramerStats s = reader.stats();
    std::fprintf(stderr,
                 "decode: %llu frames (bvh %llu, bvh_string %llu, calc %llu, calc_legacy %llu), %llu bytes, "
                 "%llu resyncs, %llu bytes skipped, %llu command packets, %llu undecodable, "
                 "%zu bytes incomplete at end%s%s\n",
                 static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(per_kind[0]),
                 static_cast<unsigned long long>(per_kind[1]), static_cast<unsigned long long>(per_kind[2]),
                 static_cast<unsigned long long>(per_kind[3]), static_cast<unsigned long long>(s.bytes),
                 static_cast<unsigned long long>(s.resyncs), static_cast<unsigned long long>(s.bytes_skipped),
                 static_cast<unsigned long long>(s.command_packets),
                 static_cast<unsigned long long>(reader.undecodable()), reader.buffered(),
                 reader.is_capture() ? " (capture file)" : "", damage_summary(reader.source_stats()).c_str());
    if (s.frames == 0) {
        std::fprintf(stderr, "decode: warning: 0 frames; the input holds no Axis Studio / Axis Neuron frame "
                             "(a text file? the wrong port's traffic?)\n");
    }
    return reader.damage().any() ? kExitDamaged : kExitOk;
}

} // namespace

AXIS_CLI_COMMAND(decode, "decode",
                 "decode FILE|-   raw captured stream -> one JSON object per frame (stats on stderr)",
                 run_decode);

} // namespace axis::cli
