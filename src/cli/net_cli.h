// Shared by the network sub-commands (serve, record, replay, dump, csv): argument parsing for
// simulator options and stream sources, Ctrl-C handling, and reading frames back from files.
#pragma once

#include "core/io/capture_file.h"
#include "core/net/receiver_config.h"
#include "core/protocol/decoder.h"
#include "core/protocol/framer.h"
#include "core/sim/simulator_config.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace axis::cli {

// Ctrl-C / SIGTERM set this; long-running commands poll it and finish cleanly.
bool interrupted();
void install_interrupt_handler();

// Parses one simulator option at argv[i] (advancing i past its value). False if argv[i] is not
// a simulator option; `error` is set when it is one but its value is bad.
//   --kind bvh|bvh-a|string|calc|bvh+calc  --rate HZ  --avatars N  --names a,b,c  --order YXZ
//   --no-disp  --ref  --bvh FILE  --capture FILE  --once
bool parse_sim_option(int argc, char** argv, int& i, SimulatorConfig& sim, std::string& error);
extern const char* const kSimOptionsUsage;

// "HOST:PORT" -> TCP.
bool parse_tcp_target(const std::string& text, ReceiverConfig& cfg);

// One option naming the live source of record, dump and csv, at argv[i] (advancing i past its
// value): "--udp PORT", "--sim", a simulator option, or "HOST:PORT" while no source is chosen yet.
// False when argv[i] is none of these; `error` is set when it is one but its value is bad.
bool parse_live_source_option(int argc, char** argv, int& i, ReceiverConfig& cfg, bool& have_source,
                              std::string& error);

// Frames from a capture file (per-sender framers, chunk times) or a raw stream file (one
// framer, no times), in stream order.
class FileFrameReader {
  public:
    bool open(const std::string& path, std::string* error);
    bool is_capture() const { return capture_; }
    // Next frame that decodes; `time_s` is the chunk's receive time (0 for raw files).
    // Frames that do not decode are counted in undecodable().
    bool next(AnyFrame& frame, double& time_s, RawFrame* raw = nullptr);
    // Next chunk of raw bytes, as recorded (raw files: blocks of 64 KiB).
    bool next_chunk(CaptureChunk& chunk);
    uint64_t undecodable() const { return undecodable_; }
    // When set, every frame that does not decode is reported there with the decoder's reason.
    void set_error_log(std::FILE* log) { error_log_ = log; }
    // True when reading failed part-way (as opposed to reaching the end).
    bool read_failed() const { return read_failed_; }
    // Framer statistics summed over every sender; bytes still waiting for the rest of a frame.
    FramerStats stats() const;
    size_t buffered() const;

  private:
    struct Source {
        uint32_t ipv4 = 0;
        uint16_t port = 0;
        std::unique_ptr<Framer> framer;
    };
    Framer& framer_for(uint32_t ipv4, uint16_t port);

    bool capture_ = false;
    CaptureReader reader_;
    std::FILE* raw_ = nullptr;
    std::vector<Source> sources_;
    Framer* current_ = nullptr;
    double current_time_ = 0;
    CaptureChunk chunk_;
    uint64_t undecodable_ = 0;
    uint64_t frames_ = 0, bytes_ = 0;
    std::FILE* error_log_ = nullptr;
    bool read_failed_ = false;
    std::string error_;
};

} // namespace axis::cli
