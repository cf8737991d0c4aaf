// Shared by the network sub-commands (serve, record, replay, dump, csv): the options for
// simulator settings and stream sources, Ctrl-C handling, and reading frames back from files.
#pragma once

#include "args.h"

#include "core/io/capture_file.h"
#include "core/net/receiver_config.h"
#include "core/protocol/decoder.h"
#include "core/protocol/framer.h"
#include "core/sim/capture_source.h"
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

// The live sources of record, dump and csv: --udp PORT, --sim and the simulator options (into
// `sim`, which cfg's source reads at start(): keep it alive while the receiver runs).
// HOST:PORT (a TCP server) is a positional argument: see parse_tcp_target.
void add_live_source_options(ArgParser& args, ReceiverConfig& cfg, SimulatorConfig& sim, bool& have_source,
                             bool with_kind = true, bool with_order = true);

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

// Frames from a capture file or a raw stream file, as the one capture source plays them
// (core/sim/capture_source.h: per-sender framers, connection boundaries, damage, timing), in
// stream order. Reads files, pipes, FIFOs and stdin ("-") alike.
class FileFrameReader {
  public:
    bool open(const std::string& path, std::string* error);
    // The timing of due_ns() (the default: the original timing).
    void set_playback(const CapturePlayback& playback) { source_.set_playback(playback); }
    bool is_capture() const { return source_.is_capture(); }
    // Next frame that decodes; `time_s` is its chunk's receive time (0 for raw files).
    // Frames that do not decode are counted in undecodable().
    bool next(AnyFrame& frame, double& time_s, RawFrame* raw = nullptr);
    // Or the next piece as the source yields it: one sender's whole frames and the bytes between
    // them (replay --raw). Do not mix with next().
    bool next_piece(CapturePiece& piece) { return source_.next(piece); }
    // When the frame last returned is due, nanoseconds after playback started.
    int64_t due_ns() const { return piece_.due_ns; }
    uint64_t undecodable() const { return undecodable_; }
    // When set, every frame that does not decode is reported there with the decoder's reason.
    void set_error_log(std::FILE* log) { error_log_ = log; }
    // True when reading failed part-way (as opposed to reaching the end); error() says why.
    bool read_failed() const { return source_.stats().read_failed; }
    const std::string& error() const { return source_.stats().error; }
    // Damaged capture chunks that were skipped (captures only).
    CaptureDamage damage() const { return source_.stats().damage; }
    // Damage, boundaries and the incomplete frames dropped at them.
    const CaptureSourceStats& source_stats() const { return source_.stats(); }
    // Framer statistics summed over every sender; bytes of an incomplete frame at the end.
    FramerStats stats() const { return source_.framer_stats(); }
    size_t buffered() const { return source_.buffered() + source_.stats().tail_bytes; }

  private:
    CaptureSource source_;
    CapturePiece piece_;
    size_t next_frame_ = 0; // in piece_.frames
    uint64_t undecodable_ = 0, frames_ = 0;
    std::FILE* error_log_ = nullptr;
    std::string error_;
};

} // namespace axis::cli
