// The simulator's Axis Studio side of the remote-control channel (protocol.md §14): reads
// command messages and produces the replies Axis Studio is believed to send (Response, then
// Result; a calibration sequence with Progress; record notifications), moves the simulated
// performer for ZeroPosition and records the stream for StartRecored/StopRecored.
// A take is written by an AsyncCaptureWriter, off the calling (streaming) thread, into a file
// that did not exist (a reused name gets a fresh numbered file: never truncated). Its Result
// names the file, once the writer opened it.
// Thread note: call everything from the thread that runs the Simulator (the take writer's
// thread is internal).
#pragma once

#include "core/net/async_capture_writer.h"
#include "core/sim/sim_commands_config.h"

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace axis {

class Simulator;

// The simulator's Result codes. Axis Studio's are unknown (remote_control.md): these are
// placeholders, documented there. Refused commands use SimCommandsConfig::refuse_code.
enum class SimResult : uint32_t {
    Ok = 0,
    UnknownCommand = 2,
    CalibrationRunning = 3, // CalibrateMotion while one runs
    AlreadyRecording = 4,
    BadTakeName = 5,
    TakeFailed = 6, // the take could not be opened or written, or lost chunks
    NotRecording = 7,
    Cancelled = 8,       // the Result of a calibration that a Cancel ended
    NothingToCancel = 9, // Cancel with no calibration running
};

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

    bool recording() const { return take_.active(); }
    uint64_t commands() const { return commands_; }
    uint64_t malformed() const { return malformed_; }
    // Commands not answered because the reply queue was full (kMaxQueuedReplies).
    uint64_t overloaded() const { return overloaded_; }
    size_t queued_replies() const { return queue_.size(); }
    // Takes that lost chunks, failed to write or were abandoned with a blocked writer.
    uint64_t incomplete_takes() const { return incomplete_takes_; }
    // Stops a take still recording: the file is closed and complete, or, when its writer stays
    // blocked (bounded wait), abandoned with a log line.
    void close();
    // Lines for a log (a take started, finished, failed, lost chunks, was abandoned). Called on
    // this object's thread.
    void set_log(std::function<void(const std::string&)> log) { log_ = std::move(log); }

    // Replies queued at most (a calibration needs 16); commands beyond are counted, not answered.
    static constexpr size_t kMaxQueuedReplies = 1024;
    // A take's open or close that makes no progress for this long is abandoned and reported.
    static constexpr int64_t kTakeStallNs = 2'000'000'000;

  private:
    void poll_take(int64_t now);
    void start_take(uint32_t index, const std::string& name, int64_t now);
    void stop_take(uint32_t index, int64_t now);
    void cancel_calibration(uint32_t index, int64_t now);
    bool calibrating() const;
    void log(const std::string& line) const;
    void queue(int64_t due_ns, const std::string& json, bool calibration = false);
    void reply(std::string_view type, std::string_view command, uint32_t index, int64_t due_ns);
    void result(std::string_view command, uint32_t index, int64_t code, std::string_view message,
                int64_t due_ns, bool calibration = false);
    void notify(std::string_view what, int64_t due_ns);

    struct Queued {
        int64_t due_ns;
        std::vector<uint8_t> bytes;
        bool calibration; // part of the running calibration's sequence (a Cancel removes it)
    };
    // A StartRecored or StopRecored whose Result waits for the take writer.
    struct Pending {
        bool waiting = false;
        uint32_t index = 0;
        int64_t since_ns = 0; // last progress (a chunk written), for kTakeStallNs
        uint64_t chunks = 0;
    };
    SimCommandsConfig cfg_;
    Simulator* sim_ = nullptr;
    CaptureTransport transport_ = CaptureTransport::Simulated;
    std::deque<Queued> queue_; // in due order
    AsyncCaptureWriter take_;
    std::function<std::string(uint32_t)> take_name_for_; // the take's name for writer attempt N
    std::string take_name_, take_path_;
    Pending start_, stop_;
    bool take_default_ = false; // the take is named take<N>
    bool stoped_notified_ = false;
    uint64_t take_lost_logged_ = 0;
    uint32_t next_default_take_ = 1; // take<N>: N goes on through the run, past names in use
    int64_t take_poll_ns_ = INT64_MAX;
    uint64_t commands_ = 0, malformed_ = 0, overloaded_ = 0, incomplete_takes_ = 0;
    uint32_t calibration_index_ = 0;
    std::function<void(const std::string&)> log_;
};

} // namespace axis
