// axis-mocap decode FILE|-   raw captured stream in, one JSON object per decoded frame out.
#include "command.h"
#include "frame_json.h"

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
    const bool from_stdin = std::strcmp(argv[1], "-") == 0;
    FILE* in = from_stdin ? stdin : std::fopen(argv[1], "rb");
    if (!in) {
        std::fprintf(stderr, "axis-mocap decode: cannot open '%s': %s\n", argv[1], std::strerror(errno));
        return 1;
    }
    // Frames are large; keep them off the stack.
    auto framer = std::make_unique<Framer>();
    auto frame = std::make_unique<AnyFrame>();
    std::vector<uint8_t> chunk(1 << 16);
    std::string out, error;
    uint64_t per_kind[4] = {}, undecodable = 0;
    bool read_error = false;
    for (;;) {
        size_t n = std::fread(chunk.data(), 1, chunk.size(), in);
        if (n == 0) {
            read_error = std::ferror(in) != 0;
            break;
        }
        framer->feed(chunk.data(), n);
        RawFrame raw;
        while (framer->next(raw)) {
            if (!decode(raw, *frame, &error)) {
                ++undecodable;
                std::fprintf(stderr, "axis-mocap decode: frame %llu (%s, %zu bytes) not decoded: %s\n",
                             static_cast<unsigned long long>(framer->stats().frames),
                             std::string(to_string(raw.kind)).c_str(), raw.size, error.c_str());
                continue;
            }
            ++per_kind[int(frame->kind)];
            append_frame_json(*frame, out);
            out += '\n';
        }
        if (out.size() > (1 << 16)) {
            std::fwrite(out.data(), 1, out.size(), stdout);
            out.clear();
        }
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    std::fflush(stdout);
    if (!from_stdin) {
        std::fclose(in);
    }
    if (read_error) {
        std::fprintf(stderr, "axis-mocap decode: error reading '%s': %s\n", argv[1], std::strerror(errno));
        return 1;
    }
    const FramerStats& s = framer->stats();
    std::fprintf(stderr,
                 "decode: %llu frames (bvh %llu, bvh_string %llu, calc %llu, calc_legacy %llu), %llu bytes, "
                 "%llu resyncs, %llu bytes skipped, %llu command packets, %llu undecodable, "
                 "%zu bytes incomplete at end\n",
                 static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(per_kind[0]),
                 static_cast<unsigned long long>(per_kind[1]), static_cast<unsigned long long>(per_kind[2]),
                 static_cast<unsigned long long>(per_kind[3]), static_cast<unsigned long long>(s.bytes),
                 static_cast<unsigned long long>(s.resyncs), static_cast<unsigned long long>(s.bytes_skipped),
                 static_cast<unsigned long long>(s.command_packets),
                 static_cast<unsigned long long>(undecodable), framer->buffered());
    return 0;
}

} // namespace

AXIS_CLI_COMMAND(decode, "decode",
                 "decode FILE|-   raw captured stream -> one JSON object per frame (stats on stderr)",
                 run_decode);

} // namespace axis::cli
