// Incremental framer: feed byte chunks of any size, get whole frames back in stream order.
// Resynchronises after garbage, skips command packets and unknown tokens, never holds more
// than kMaxBuffer bytes. Identical output whatever the chunking.
#pragma once

#include "frame_kind.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace axis {

struct FramerStats {
    uint64_t frames = 0;         // frames emitted (all kinds)
    uint64_t bytes = 0;          // bytes fed
    uint64_t resyncs = 0;        // times framing was lost and a scan started
    uint64_t bytes_skipped = 0;  // bytes dropped as garbage (not counting command packets)
    uint64_t command_packets = 0; // 0xAAFF packets skipped whole
};

// A frame as bytes. `data` points into the framer's buffer and is valid only until the next
// call to feed()/next()/reset().
struct RawFrame {
    FrameKind kind;
    const uint8_t* data;
    size_t size;
};

class Framer {
public:
    static constexpr size_t kMaxBuffer = 1 << 16;

    Framer();

    // Append bytes. Never blocks, never fails; garbage is counted and dropped.
    void feed(const uint8_t* data, size_t size);
    // The next complete frame, if any. Call repeatedly until false after each feed().
    bool next(RawFrame& out);
    // Forget everything buffered (e.g. on reconnect). Stats are kept.
    void reset();

    const FramerStats& stats() const { return stats_; }
    size_t buffered() const { return end_ - begin_; }

private:
    enum class Scan { Frame, NeedMore, Garbage };
    Scan try_frame(RawFrame& out);
    void drop(size_t n, bool garbage);
    void compact();

    std::vector<uint8_t> buf_; // fixed capacity kMaxBuffer, allocated once
    size_t begin_ = 0, end_ = 0;
    bool resyncing_ = false;
    FramerStats stats_;
};

} // namespace axis
