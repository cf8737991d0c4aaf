// Everything between raw bytes and the consumers: framer output is decoded, routed to the
// avatar's mailboxes, counted in per-avatar stats, copied into the record queue, and turned
// into events. One writer thread calls the network-side functions: the receiver's network thread,
// whatever feeds it (a socket, the in-process simulator, relay packets), or a test driving the
// pipeline directly. Any thread may call the reader side, which never waits for the writer.
#pragma once

#include "core/base/frame_mailbox.h"
#include "core/base/spsc_ring.h"
#include "core/net/avatar_stats.h"
#include "core/net/frame_info.h"
#include "core/net/frame_observer.h"
#include "core/net/receiver_config.h"
#include "core/net/receiver_event.h"
#include "core/net/record_queue.h"
#include "core/protocol/decoder.h"
#include "core/protocol/framer.h"

#include <atomic>
#include <memory>
#include <mutex>
#include <string_view>
#include <vector>

namespace axis {

namespace relay {
class RelayOutbox;
}

struct PipelineOptions {
    int max_avatars = kMaxAvatars; // 1..kMaxAvatars (core/protocol/avatar_limit.h)
    int stale_timeout_ms = 1000;
    size_t record_frames = 0; // 0: no record queue
    size_t event_capacity = 256;
    // Sees every decoded BVH frame on the writer thread, and each reset() (nullptr: none).
    std::shared_ptr<FrameObserver> observer;
    // A stage's relay: every BVH frame also becomes a pose packet there (nullptr: none).
    std::shared_ptr<relay::RelayOutbox> relay;
};

class FramePipeline {
  public:
    FramePipeline();
    ~FramePipeline();

    // Not thread-safe: call while no writer runs. Allocates every buffer the steady state needs.
    void reset(const PipelineOptions& options);

    // ---- writer side (one thread) ----
    // Feeds bytes through `framer` (one per TCP connection or UDP sender) and handles every
    // complete frame. Never allocates once every avatar has been seen.
    void feed(Framer& framer, const uint8_t* data, size_t size, int64_t now_ns);
    // Handles one already framed frame.
    void handle(const RawFrame& raw, int64_t now_ns);
    // Stale detection, and fps 0 for streams silent for a second; call a few times per second
    // even without data.
    void tick(int64_t now_ns);
    void post_event(ReceiverEventType type, std::string_view message, int64_t now_ns);
    void count_connect();
    void count_disconnect();
    // A UDP sender's reassembly state was taken for a new sender; `bytes_lost` were buffered.
    void count_sender_eviction(uint64_t bytes_lost);
    void set_thread_cpu_ns(int64_t ns);
    // Publishes the totals for stats(); feed() does it too.
    void publish_totals();

    // ---- reader side (any thread) ----
    bool poll_event(ReceiverEvent& out);
    void avatars(std::vector<AvatarInfo>& out) const;
    bool avatar(uint32_t avatar_index, AvatarInfo& out) const;
    int64_t find_avatar(std::string_view name) const;
    bool latest_bvh(uint32_t avatar_index, BvhFrame& out, FrameInfo* info) const;
    bool latest_calc(uint32_t avatar_index, CalcFrame& out, FrameInfo* info) const;
    bool latest_calc_legacy(uint32_t avatar_index, LegacyCalcFrame& out, FrameInfo* info) const;
    bool pop_recorded(AnyFrame& out, FrameInfo* info);
    bool pop_recorded_raw(std::vector<uint8_t>& bytes, FrameInfo* info);
    size_t recorded_pending() const;
    ReceiverStats stats() const;

    struct Slot;

  private:
    Slot* slot_for(uint32_t avatar_index, const AvatarName& name, int64_t now_ns);
    Slot* find_slot(uint32_t avatar_index) const;
    void publish_info(Slot& slot);
    // AvatarAdded / AvatarLost into the event queue (an overflow is counted).
    void post_avatar_event(ReceiverEventType type, uint32_t avatar_index, const AvatarName& name,
                           int64_t now_ns);

    PipelineOptions options_;
    std::unique_ptr<Slot[]> slots_;
    int slot_count_ = 0; // writer only
    std::atomic<int> published_slots_{0};
    std::unique_ptr<AnyFrame> scratch_; // writer only
    ReceiverStats totals_;              // writer only
    uint64_t framer_resyncs_seen_ = 0;  // writer only: resyncs already attributed
    uint64_t pending_resyncs_ = 0;
    int64_t last_decode_error_event_ns_ = 0;
    int64_t last_overflow_event_ns_ = 0;
    SpscRing<ReceiverEvent> events_;
    RecordQueue record_;
    mutable FrameMailbox<ReceiverStats> totals_box_;

    mutable std::mutex reader_mutex_; // serialises readers; the writer never takes it
    std::vector<uint8_t> pop_buffer_; // reader side, under reader_mutex_
    mutable std::mutex event_reader_mutex_;
};

} // namespace axis
