// Shared by the network sub-commands (serve, record, replay, dump, csv): the options for
// simulator settings and stream sources, Ctrl-C handling, and reading frames back from files.
#pragma once

#include "args.h"

#include "core/io/capture_file.h"
#include "core/net/receiver_config.h"
#include "core/net/sender_table.h"
#include "core/protocol/decoder.h"
#include "core/protocol/framer.h"
#include "core/sim/simulator_config.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace axis::cli {

// The first SIGINT / SIGTERM sets interrupted(): long-running commands poll it and finish
// cleanly. A second one exits at once with kExitInterrupted.
bool interrupted();
void install_interrupt_handler();
// After the first signal, exits with kExitError and a message if the process has not exited
// or called output_unblocked() within `grace_ms` (e.g. its output blocks). Call once, after
// install_interrupt_handler().
void exit_if_stuck_after_interrupt(const char* command, int grace_ms);
// The blocking part is over (e.g. the capture is closed): exit_if_stuck_after_interrupt() stands down.
void output_unblocked();

// --kind (bvh|bvh-a|string|calc|bvh+calc) --rate --avatars --names --order --no-disp --ref --bvh --capture
// --once. Without `with_kind` / `with_order`, --kind / --order are left to the command (csv and dump give
// them a meaning of their own that also sets the simulator's).
void add_sim_options(ArgParser& args, SimulatorConfig& sim, bool with_kind = true, bool with_order = true);

// The live sources of record, dump and csv: --udp PORT, --sim and the simulator options.
// HOST:PORT (a TCP server) is a positional argument: see parse_tcp_target.
void add_live_source_options(ArgParser& args, ReceiverConfig& cfg, bool& have_source, bool with_kind = true,
                             bool with_order = true);

// An --order option: one of the six rotation orders into each of `targets`.
void add_order_option(ArgParser& args, std::string help, std::vector<RotationOrder*> targets);
// --udp HOST:PORT as a destination (serve, replay): sets `host`, `port` and `enabled`.
void add_udp_destination(ArgParser& args, std::string help, std::string& host, uint16_t& port, bool& enabled);

// "HOST:PORT" -> TCP (port 1..65535).
bool parse_tcp_target(const std::string& text, ReceiverConfig& cfg);
// HOST:PORT as the positional argument of record and dump.
void add_tcp_target(ArgParser& args, ReceiverConfig& cfg, bool& have_source);

// --frames N (the same meaning in every command: N frames, every avatar's counted; this is the one
// place that says so, after the command's own `what`) and --duration S (seconds, > 0).
void add_frames_option(ArgParser& args, uint64_t& frames, const char* what = "stop after N frames");
void add_duration_option(ArgParser& args, double& seconds);

// Frames from a capture file (per-sender framers, chunk times) or a raw stream file (one
// framer, no times), in stream order. Reads files, pipes, FIFOs and stdin ("-") alike: the
// bytes read to tell the formats apart are not lost.
class FileFrameReader {
  public:
    bool open(const std::string& path, std::string* error);
    bool is_capture() const { return capture_; }
    // Next frame that decodes; `time_s` is the chunk's receive time (0 for raw files).
    // Frames that do not decode are counted in undecodable().
    bool next(AnyFrame& frame, double& time_s, RawFrame* raw = nullptr);
    // Next chunk of raw bytes, as recorded (raw files: blocks of 64 KiB). Skips boundaries.
    bool next_chunk(CaptureChunk& chunk);
    uint64_t undecodable() const { return undecodable_; }
    // When set, every frame that does not decode is reported there with the decoder's reason.
    void set_error_log(std::FILE* log) { error_log_ = log; }
    // True when reading failed part-way (as opposed to reaching the end); error() says why.
    bool read_failed() const { return read_failed_; }
    const std::string& error() const { return read_error_; }
    // Damaged capture chunks that were skipped (captures only).
    CaptureDamage damage() const { return reader_.damage(); }
    // Connection boundaries met (captures only): the framers were reset there.
    uint64_t boundaries() const { return boundaries_; }
    // Framer statistics summed over every sender; bytes still waiting for the rest of a frame.
    FramerStats stats() const;
    size_t buffered() const;

  private:
    bool read_chunk(CaptureChunk& chunk);

    bool capture_ = false;
    std::string path_;
    CaptureReader reader_;
    std::FILE* raw_ = nullptr;
    bool raw_owned_ = false;
    std::vector<uint8_t> pending_; // the sniffed bytes of a raw stream, read again first
    SenderTable senders_;          // the receiver's own bounded table: replay frames as live did
    Framer* current_ = nullptr;
    double current_time_ = 0;
    CaptureChunk chunk_;
    uint64_t undecodable_ = 0, boundaries_ = 0;
    uint64_t frames_ = 0, bytes_ = 0;
    std::FILE* error_log_ = nullptr;
    bool read_failed_ = false;
    std::string error_, read_error_;
};

// The summary of what a file reader skipped, e.g. ", 2 damaged chunks (1234 bytes) skipped";
// empty when nothing was damaged.
std::string damage_summary(const FileFrameReader& reader);

} // namespace axis::cli
