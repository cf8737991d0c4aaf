// libFuzzer target: the capture reader on arbitrary bytes, read through a stream as from a pipe
// (with the first bytes already consumed, as format sniffing does). Every chunk it returns must
// be within the format's limits, and what it returns plus what it skipped never exceeds the input.
#include "core/io/capture_file.h"

#include <cstdio>
#include <cstring>

using namespace axis;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const size_t prefix = size < 8 ? size : 8;
    std::FILE* f = fmemopen(const_cast<uint8_t*>(data + prefix), size - prefix, "rb");
    if (size == prefix) {
        f = std::fopen("/dev/null", "rb"); // fmemopen rejects an empty buffer
    }
    if (!f) {
        return 0;
    }
    CaptureReader reader;
    reader.set_report_boundaries(size % 2 == 0);
    if (!reader.open_stream(f, true, data, prefix, "fuzz")) {
        return 0;
    }
    CaptureChunk chunk;
    uint64_t returned = 0;
    while (reader.next(chunk)) {
        if (chunk.bytes.size() > kCaptureMaxChunk || chunk.time_ns < 0 || chunk.time_ns > kCaptureMaxTimeNs ||
            (chunk.boundary && !chunk.bytes.empty())) {
            __builtin_trap();
        }
        returned += chunk.bytes.size() + kCaptureChunkHeaderSizeV1;
    }
    if (returned + reader.damage().bytes_skipped > size) {
        __builtin_trap(); // bytes were invented or counted twice
    }
    return 0;
}
