// The in-process Axis Studio of a receiver (Transport::Simulated): a Simulator makes the stream
// bytes and SimCommands answers the remote control, behind net/byte_source.h, so the receiver
// reads them like any other source and net/ does not depend on sim/. Each chunk is handed over
// when it falls due, as if read from a socket; a capture's UDP chunks keep their senders.
#pragma once

#include "core/net/byte_source.h"
#include "core/remote/remote_message.h"
#include "core/sim/sim_commands.h"
#include "core/sim/simulator.h"
#include "core/sim/simulator_config.h"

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

class SimulatedSource final : public ByteSource {
  public:
    // Owner thread: loads the simulator's source (a BVH file, a capture); false with a message.
    bool open(const SimulatorConfig& config, std::string* error);

    // The pieces the session is made of, on the network thread (and in tests, on theirs):
    // The next chunk; its bytes stay valid until the next call. False when the source has played
    // out (a file without looping): like a server that closed.
    bool next(SourceChunk& chunk);
    // The receiver took `chunk` in at now_ns (a take the simulator records gets the bytes it sent).
    void streamed(const SourceChunk& chunk, int64_t now_ns);
    // Bytes of remote-control requests (0xD4DF messages, in any chunking).
    void request(const uint8_t* data, size_t size, int64_t now_ns);
    // The replies due by now_ns, as stream bytes, into `out`; false when none are due.
    bool replies(int64_t now_ns, std::vector<uint8_t>& out);
    // When the next queued reply falls due (INT64_MAX: none).
    int64_t next_reply_ns() const;
    // Once next() said the source played out: what it lost on the way (a capture's damaged chunks
    // and frames cut at its connection boundaries), worded like the CLI's summaries (", 2 damaged
    // chunk(s) (1234 bytes) skipped"); empty when nothing was lost.
    std::string summary() const;

    // ByteSource. open(error) only says whether open(config, error) succeeded: the factory
    // (simulated_source) opens it, so its error is the one start() reports.
    bool open(std::string* error) override;
    bool connected() const override { return true; } // open: it plays from the start
    void begin(ByteSink& sink, int64_t now_ns) override;
    bool wait(const Socket& wake, int64_t now_ns) override;
    // The replies due, then the chunk due (one per call, as a socket read), then, once played
    // out, a Disconnected that says what the capture lost, as `decode` and `replay` do.
    void read(ByteSink& sink, const std::atomic<bool>& stop) override;
    void send(RemoteChannel& remote, int64_t now_ns) override;
    void end(ByteSink& sink, int64_t now_ns) override;
    // The session ended: finishes a take still recording.
    void close() override;

  private:
    Simulator sim_;
    bool open_ = false;
    bool capture_ = false; // a capture file plays
    SimCommands commands_;
    RemoteMessageReader requests_; // the request bytes, read as Axis Studio reads them
    std::unique_ptr<SimBatch> batch_ = std::make_unique<SimBatch>();
    // Network thread: the session's clock and the chunk waiting for its time.
    int64_t start_ns_ = 0;
    SourceChunk chunk_;
    bool have_ = false;
    bool ended_ = false;
    std::vector<uint8_t> replies_; // the replies due, as stream bytes
};

// What ReceiverConfig::source takes for a simulated session: each start() opens a fresh
// simulator from a copy of `config`.
ByteSourceFactory simulated_source(const SimulatorConfig& config);

} // namespace axis
