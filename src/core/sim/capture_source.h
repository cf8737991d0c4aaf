// The one way a capture (or a raw stream file) is played back, whatever consumes it: decode,
// replay (JSON, raw bytes, TCP, UDP), csv, bvh, serve --capture and the simulated receiver.
// Each piece it yields holds one sender's bytes cut at whole-frame boundaries: every frame in it
// is complete, and the bytes between frames (filler, command packets, garbage) are kept as
// recorded. An incomplete frame is held until the rest of it arrives from the same sender; at a
// connection boundary (a reconnect the receiver saw) or the end of the file it is dropped and
// counted, never spliced onto what follows. Each piece carries its receive time and the time it
// is due at the chosen playback speed. Engine-free, no sockets.
#pragma once

#include "core/io/capture_file.h"
#include "core/net/sender_table.h"
#include "core/protocol/frame_kind.h"
#include "core/protocol/framer.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace axis {

struct CaptureFrameRef {
    uint32_t offset = 0; // into CapturePiece::bytes
    uint32_t size = 0;
    FrameKind kind = FrameKind::Bvh;
};

struct CapturePiece {
    int64_t time_ns = 0;      // receive time, nanoseconds since the capture started (raw streams: 0)
    int64_t due_ns = 0;       // when to play it, nanoseconds after playback started (see CapturePlayback)
    uint32_t source_ipv4 = 0; // the sender (0 for a TCP stream or a raw file)
    uint16_t source_port = 0;
    std::vector<uint8_t> bytes;          // whole frames of that sender, never a partial one
    std::vector<CaptureFrameRef> frames; // every frame in `bytes`, in order
};

struct CapturePlayback {
    double speed = 1;                 // timing scale: 2 = twice as fast (> 0)
    bool fast = false;                // every piece due at once
    bool loop = false;                // start over at the end (files only, not pipes)
    int64_t loop_gap_ns = 16'666'667; // between the last piece of a pass and the first of the next
};

struct CaptureSourceStats {
    CaptureDamage damage;     // skipped by the capture reader (the first pass only, when looping)
    uint64_t boundaries = 0;  // connection boundaries met
    uint64_t cut_frames = 0;  // incomplete frames dropped at a boundary
    uint64_t cut_bytes = 0;   // their bytes
    uint64_t tail_bytes = 0;  // incomplete at the end of the file (the last pass's)
    uint64_t passes = 0;      // passes begun (looping)
    bool read_failed = false; // reading failed part-way (not damage: an I/O error)
    std::string error;        // why
};

// What CaptureSource::open accepts.
enum class CaptureInput : uint8_t {
    Any,         // files, pipes, FIFOs, devices and stdin ("-")
    RegularFile, // a regular file only, checked before a byte is read (e.g. to loop it)
};

class CaptureSource {
  public:
    // A raw stream file is read in blocks of this size, as one sender without times.
    static constexpr size_t kRawBlock = 1 << 16;

    CaptureSource();
    ~CaptureSource();
    CaptureSource(const CaptureSource&) = delete;
    CaptureSource& operator=(const CaptureSource&) = delete;

    // A capture or a raw stream, told apart by the first bytes; files, pipes, FIFOs and stdin
    // ("-") alike: the bytes read to tell them apart are not lost.
    bool open(const std::string& path, std::string* error = nullptr, CaptureInput input = CaptureInput::Any);
    void set_playback(const CapturePlayback& playback) { playback_ = playback; }
    bool is_capture() const { return capture_; }
    const CaptureHeader& header() const { return reader_.header(); }
    // The next piece with bytes in it; false at the end or when reading failed (stats() says).
    bool next(CapturePiece& piece);
    const CaptureSourceStats& stats() const;
    // The framers' statistics summed over every sender (bytes: every byte read).
    FramerStats framer_stats() const { return senders_.stats(); }
    // Bytes held now for incomplete frames.
    size_t buffered() const { return senders_.buffered(); }
    void close();

  private:
    struct Pending {
        uint32_t ipv4 = 0;
        uint16_t port = 0;
        bool used = false;
        std::vector<uint8_t> bytes; // fed to the slot's framer and not yet handed out
    };
    bool read_chunk(CaptureChunk& chunk);
    bool rewind();
    // Drops every sender's incomplete frame; returns how many senders had one, adds the bytes.
    uint64_t drop_incomplete(uint64_t& bytes);
    bool cut(Pending& p, Framer& framer, CapturePiece& piece);

    bool capture_ = false, ended_ = false;
    CaptureReader reader_;
    std::FILE* raw_ = nullptr;
    bool raw_owned_ = false;
    std::vector<uint8_t> sniffed_; // the first bytes of a raw stream, read again first
    SenderTable senders_;
    std::vector<Pending> pending_; // by SenderTable slot
    CaptureChunk chunk_;
    CapturePlayback playback_;
    int64_t pass_offset_ns_ = 0, last_time_ns_ = 0;
    uint64_t pieces_in_pass_ = 0;
    mutable CaptureSourceStats stats_;
};

// What a capture's playback skipped, e.g. ", 2 damaged chunk(s) (1234 bytes) skipped"; empty
// when nothing was damaged or cut. The one wording of it: the CLI's summaries and the end of a
// simulated session (the Godot receiver's disconnected reason) both print it.
std::string damage_summary(const CaptureSourceStats& stats);

} // namespace axis
