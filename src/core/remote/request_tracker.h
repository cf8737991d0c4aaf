// Tracks remote-control requests through their replies (protocol.md §14): each request gets a
// unique 32-bit Index; replies are matched on (Command, Index) and reported as events through
// Response, Progress and Result; a request that hears nothing for timeout_ms reports NoReply.
// Notify messages are passed on. Malformed, unknown and unmatched messages are counted and
// otherwise ignored. Single-threaded: RemoteChannel adds the locking.
#pragma once

#include "core/remote/remote_command.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace axis {

enum class RemoteStage : uint8_t {
    Response,   // accepted by Axis Studio, will run
    Progress,   // calibration progress (extra_type says which step)
    Result,     // final; code 0 reads as success (an inference, see docs/remote_control.md)
    NoReply,    // timed out: nothing heard for timeout_ms; final
    SendFailed, // never sent (not connected, bad parameters, too many pending); final
    Notify,     // unsolicited (record started / stopped / finished); id 0
};
std::string_view to_string(RemoteStage stage);

struct RemoteEvent {
    uint32_t id = 0; // the request's Index
    RemoteStage stage = RemoteStage::Result;
    std::string command;
    int64_t code = 0; // Result: as sent (-1 when absent); NoReply / SendFailed: -1
    std::string message;
    // Progress
    std::string extra_type;
    std::vector<std::string> poses; // the calibration's pose list, as last announced
    std::string pose;
    int64_t value = 0; // PreparePose: countdown; PoseCollect: progress 0..100
    // Notify
    std::string notify; // "RecordStarted", "RecordStoped", "RecordFinished", ...
    std::string take_dir, take_name, suffix;
    // Milliseconds from sending the request to this event (0 for Notify).
    double elapsed_ms = 0;
};

struct RemoteStats {
    uint64_t requests = 0;
    uint64_t replies = 0; // matched Response / Progress / Result
    uint64_t notifies = 0;
    uint64_t malformed = 0; // not a JSON object, or a bad frame body (last_rejected() says why)
    uint64_t unknown = 0;   // unknown Type (or none)
    uint64_t unmatched = 0; // Response / Progress / Result for no pending (Command, Index)
    uint64_t timeouts = 0;
    uint64_t send_failures = 0;
    uint64_t replies_dropped = 0;  // RemoteChannel: queue full (Response / Progress first)
    uint64_t notifies_dropped = 0; // RemoteChannel: queue full
};

class RequestTracker {
  public:
    static constexpr size_t kMaxPending = 256;

    explicit RequestTracker(uint32_t first_index = 1) : next_index_(first_index) {}
    void set_timeout_ms(int ms) { timeout_ms_ = ms > 0 ? ms : 1; }
    int timeout_ms() const { return timeout_ms_; }

    // A new request: its unique Index (never 0, never one still pending). `now_ns` starts the
    // timeout. Returns 0 when kMaxPending requests are already waiting (nothing added).
    uint32_t add(std::string_view command, int64_t now_ns);
    // A request that could not be sent: reports SendFailed and forgets it.
    void fail(uint32_t index, std::string_view why, int64_t now_ns, std::vector<RemoteEvent>& out);
    // One received message's JSON text.
    void on_message(std::string_view json, int64_t now_ns, std::vector<RemoteEvent>& out);
    // Reports NoReply for every request silent for timeout_ms.
    void expire(int64_t now_ns, std::vector<RemoteEvent>& out);
    void count_malformed(std::string_view why) {
        ++stats_.malformed;
        last_rejected_ = std::string(why);
    }
    void count_send_failure() { ++stats_.send_failures; }

    size_t pending() const { return pending_.size(); }
    // Why the last malformed message was rejected ("duplicate key \"Index\"", ...).
    const std::string& last_rejected() const { return last_rejected_; }
    const RemoteStats& stats() const { return stats_; }

  private:
    struct Pending {
        uint32_t index;
        std::string command;
        int64_t sent_ns;
        int64_t last_ns;
        std::vector<std::string> poses;
        uint64_t malformed_at; // stats_.malformed when it was sent
    };
    Pending* find(uint32_t index);
    void erase(uint32_t index);

    std::vector<Pending> pending_;
    uint32_t next_index_;
    int timeout_ms_ = 3000;
    RemoteStats stats_;
    std::string last_rejected_;
};

} // namespace axis
