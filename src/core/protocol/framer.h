// Incremental framer: feed byte chunks of any size, get whole frames back in stream order.
// Resynchronises after garbage, skips command packets and unknown tokens, never holds more
// than kMaxBuffer bytes. Identical output whatever the chunking, and linear time on any input.
#pragma once

#include "bvh_string_scanner.h"
#include "frame_kind.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace axis {

struct FramerStats {
    uint64_t frames = 0;          // frames emitted (all kinds)
    uint64_t bytes = 0;           // bytes fed
    uint64_t resyncs = 0;         // times framing was lost and a scan started
    uint64_t bytes_skipped = 0;   // bytes dropped as garbage (not counting command packets)
    uint64_t command_packets = 0; // 0xAAFF packets skipped whole
    uint64_t remote_messages = 0; // 0xD4DF remote-control messages (core/remote), handed to the sink
};

// A frame as bytes. `data` points into the framer's buffer (or into the bytes given to feed())
// and is valid only until the next call to feed()/next()/reset().
struct RawFrame {
    FrameKind kind;
    const uint8_t* data;
    size_t size;
};

// Plausibility limits: a header announcing more than this is garbage, not a frame. They keep
// every frame (and so the buffer) far below kMaxBuffer.
constexpr size_t kMaxGenCRigidBodies = 128;      // 44-byte records
constexpr size_t kMaxGenCGroundablePoints = 256; // 128-byte records
constexpr size_t kMaxGenCGroundingBones = 256;   // 4-byte records
constexpr size_t kMaxCalcDataBytes = 8192;       // 60 body parts of at most 88 bytes fit easily
constexpr size_t kMaxLegacyCalcFloats = 1024;    // 60 bones x 16 + flags
constexpr size_t kMaxStringFrameBytes = 8192;    // 366 values of up to 16 characters, name, "||"
constexpr size_t kMaxStringNameBytes = 64;
// Command packets are buffered whole and skipped only when plausible; a header announcing more
// is garbage, so it cannot swallow the frames behind it.
constexpr size_t kMaxCommandDataBytes = 4096; // 0xAAFF CommandPackHeader payload

class Framer {
  public:
    static constexpr size_t kMaxBuffer = 1 << 16;

    Framer();
    // exhaustive: scan every string candidate from scratch, one byte on after each rejection;
    // slower. Only for tests, which check that the fast path's skips emit exactly the same.
    explicit Framer(bool exhaustive);

    // Hands the framer the next bytes of the stream. Never blocks, never fails; garbage is
    // counted and dropped. The bytes are not copied here: `data` must stay valid until next()
    // has returned false (an incomplete frame's bytes are copied in then). Feeding again before
    // that copies what is left of the previous chunk first, as far as the buffer allows.
    void feed(const uint8_t* data, size_t size);
    // The next complete frame, if any. Call repeatedly until false after each feed().
    bool next(RawFrame& out);
    // Forget everything buffered (e.g. on reconnect). Stats are kept.
    void reset();

    // Receives every whole 0xD4DF message (remote_scan.h; read by core/remote) in stream order, during
    // next(); without a sink they are skipped.
    using RemoteSink = void (*)(void* context, const uint8_t* message, size_t size);
    void set_remote_sink(RemoteSink sink, void* context) {
        remote_sink_ = sink;
        remote_context_ = context;
    }

    const FramerStats& stats() const { return stats_; }
    // Bytes held for an incomplete frame (plus unread input), e.g. a truncated final frame.
    size_t buffered() const { return end_ - begin_ + (in_size_ - in_pos_); }

  private:
    enum class Scan { Frame, NeedMore, Garbage, Command, Filler, Remote };
    struct Step {
        Scan scan;
        size_t size; // bytes of the frame / packet / garbage run
        FrameKind kind;
    };
    Step scan(const uint8_t* p, size_t n);
    void consume(size_t n, bool from_buffer);
    void top_up();

    std::vector<uint8_t> buf_; // fixed capacity kMaxBuffer, allocated once
    size_t begin_ = 0, end_ = 0;
    const uint8_t* in_ = nullptr; // the chunk given to feed(), read in place
    size_t in_size_ = 0, in_pos_ = 0;
    uint64_t pos_ = 0;          // stream offset of the next unconsumed byte
    bool resyncing_ = false;    // inside a garbage run: counts one resync per run
    bool after_string_ = false; // CR/LF/NUL/space after a string frame are filler, not garbage
    bool exhaustive_ = false;
    StringScanState string_scan_; // progress on a string candidate at the stream position
    uint64_t string_floor_ = 0;   // no string frame starts before this offset: a rejected one reaches it
    FramerStats stats_;
    RemoteSink remote_sink_ = nullptr;
    void* remote_context_ = nullptr;
};

} // namespace axis
