// The simulator's Axis Studio side of the remote-control channel (protocol.md §14): reads
// command messages and produces the replies Axis Studio is believed to send (Response, then
// Result; a calibration sequence with Progress; record notifications), moves the simulated
// performer for ZeroPosition and records the stream for StartRecored/StopRecored.
// Single-threaded: call everything from the thread that runs the Simulator.
#pragma once

#include "core/io/capture_file.h"
#include "core/sim/sim_commands_config.h"

#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

namespace axis {

class Simulator;

class SimCommands {
  public:
    // `sim` (may be null) is the simulator whose performer ZeroPosition moves.
    void configure(const SimCommandsConfig& config, Simulator* sim, CaptureTransport transport);
    ~SimCommands();

    // One received command's JSON text. Replies are queued (see take()).
    void handle(std::string_view json, int64_t now_ns);
    // Moves replies that are due into the output; call often. Returns bytes to send to every
    // client (empty when none).
    bool take(int64_t now_ns, std::vector<uint8_t>& out);
    // When the next queued reply is due (INT64_MAX: none).
    int64_t next_due_ns() const;
    // Every byte the simulator sends, so a take being recorded gets it.
    void on_stream(const uint8_t* data, size_t size, int64_t now_ns);

    bool recording() const { return capture_.is_open(); }
    uint64_t commands() const { return commands_; }
    uint64_t malformed() const { return malformed_; }
    // Stops a take still recording (the file is closed and complete).
    void close();

  private:
    void queue(int64_t due_ns, const std::string& json);
    void reply(std::string_view type, std::string_view command, uint32_t index, int64_t due_ns);
    void result(std::string_view command, uint32_t index, int64_t code, std::string_view message,
                int64_t due_ns);
    void notify(std::string_view what, int64_t due_ns);

    struct Queued {
        int64_t due_ns;
        std::vector<uint8_t> bytes;
    };
    SimCommandsConfig cfg_;
    Simulator* sim_ = nullptr;
    CaptureTransport transport_ = CaptureTransport::Simulated;
    std::deque<Queued> queue_; // in due order
    CaptureWriter capture_;
    std::string take_name_;
    uint64_t commands_ = 0, malformed_ = 0;
    int64_t calibration_busy_until_ = 0;
};

} // namespace axis
