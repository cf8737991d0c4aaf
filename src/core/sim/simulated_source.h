// The in-process Axis Studio of a receiver (Transport::Simulated): a Simulator makes the stream
// bytes and SimCommands answers the remote control, behind net/frame_source.h, so the receiver
// reads them like any other source and net/ does not depend on sim/.
#pragma once

#include "core/net/frame_source.h"
#include "core/remote/remote_message.h"
#include "core/sim/sim_commands.h"
#include "core/sim/simulator.h"
#include "core/sim/simulator_config.h"

#include <memory>
#include <string>

namespace axis {

class SimulatedSource final : public FrameSource {
  public:
    // Loads the simulator's source (a BVH file, a capture); false with a message.
    bool open(const SimulatorConfig& config, std::string* error);

    bool next(SourceChunk& chunk) override;
    void streamed(const SourceChunk& chunk, int64_t now_ns) override;
    void request(const uint8_t* data, size_t size, int64_t now_ns) override;
    bool replies(int64_t now_ns, std::vector<uint8_t>& out) override;
    int64_t next_reply_ns() const override;
    void close() override;
    std::string summary() const override;

  private:
    Simulator sim_;
    bool capture_ = false; // a capture file plays
    SimCommands commands_;
    RemoteMessageReader requests_; // the request bytes, read as Axis Studio reads them
    std::unique_ptr<SimBatch> batch_ = std::make_unique<SimBatch>();
};

// What ReceiverConfig::source takes for a simulated session: each start() opens a fresh
// simulator from a copy of `config`.
FrameSourceFactory simulated_source(const SimulatorConfig& config);

} // namespace axis
