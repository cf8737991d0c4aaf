// What the receiver reads when no socket is involved (Transport::Simulated): an in-process
// source of stream bytes that also answers remote-control requests, as Axis Studio does down a
// connection. net/ knows only this interface; sim/ implements it (the simulator and capture
// playback, sim/simulated_source.h), so the receiver does not depend on what plays.
//
// Thread note: a source is opened by Receiver::start() on the caller's thread; every method is
// then called on the receiver's network thread, and close() after that thread has ended.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace axis {

// One chunk of stream bytes, as if read from a socket at due_ns.
struct SourceChunk {
    int64_t due_ns = 0; // nanoseconds after the session started
    const uint8_t* data = nullptr;
    size_t size = 0;
    // A replayed UDP capture keeps its senders apart: the chunk's original sender (0: the one
    // stream of a connection).
    uint32_t source_ipv4 = 0;
    uint16_t source_port = 0;
};

class FrameSource {
  public:
    virtual ~FrameSource() = default;

    // The next chunk; its bytes stay valid until the next call. False when the source has played
    // out (a file without looping): like a server that closed.
    virtual bool next(SourceChunk& chunk) = 0;
    // The receiver took `chunk` in at now_ns (a take the source records gets the bytes it sent).
    virtual void streamed(const SourceChunk& chunk, int64_t now_ns) = 0;
    // Bytes of remote-control requests (0xD4DF messages, in any chunking).
    virtual void request(const uint8_t* data, size_t size, int64_t now_ns) = 0;
    // The replies due by now_ns, as stream bytes, into `out`; false when none are due.
    virtual bool replies(int64_t now_ns, std::vector<uint8_t>& out) = 0;
    // When the next queued reply falls due (INT64_MAX: none).
    virtual int64_t next_reply_ns() const = 0;
    // The session ended: finish what the source holds open (a take still recording).
    virtual void close() = 0;
    // Once next() said the source played out: what it lost on the way (a capture's damaged chunks
    // and frames cut at its connection boundaries), worded like the CLI's summaries (", 2 damaged
    // chunk(s) (1234 bytes) skipped"); empty when nothing was lost.
    virtual std::string summary() const = 0;
};

// Opens a fresh source for each session (each Receiver::start), or says why it cannot.
using FrameSourceFactory = std::function<std::unique_ptr<FrameSource>(std::string* error)>;

} // namespace axis
