// The receiver's half of the remote-control channel, shared between the main thread (which
// asks for commands and polls events) and the network thread (which sends the bytes, hands
// every received 0xD4DF message in and checks timeouts). Every call takes a short mutex and
// none waits for the network: request() only queues.
#pragma once

#include "core/remote/request_tracker.h"

#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

namespace axis {

class RemoteChannel {
  public:
    // Replies and notifications wait in queues of their own, so a flood of Notify messages can
    // never push out a Result. Beyond kMaxNotifies the oldest notification is dropped; beyond
    // kMaxEvents the oldest Response / Progress is (a final event only when nothing else is
    // left). Both are counted in stats().
    static constexpr size_t kMaxEvents = 1024;
    static constexpr size_t kMaxNotifies = 1024;

    RemoteChannel();
    void set_timeout_ms(int ms);
    // Forget pending requests, queued bytes and events (a new start()).
    void reset();

    // ---- main thread ----
    // Queues a request and returns its Index. A request that cannot be built still gets an
    // Index, and a SendFailed event says why; with RequestTracker::kMaxPending requests waiting
    // it returns 0 and the SendFailed event carries id 0.
    uint32_t request(const RemoteRequest& request, int64_t now_ns);
    // The oldest event of either queue, in the order they arrived.
    bool poll(RemoteEvent& out);
    RemoteStats stats() const;

    // ---- network thread ----
    struct Outgoing {
        uint32_t index = 0;
        std::vector<uint8_t> bytes;
    };
    bool take_outgoing(Outgoing& out);
    // The request could not be sent (no connection, send error).
    void fail(uint32_t index, std::string_view why, int64_t now_ns);
    // One whole 0xD4DF message as the framer found it.
    void on_message(const uint8_t* message, size_t size, int64_t now_ns);
    // The JSON text of one message (the simulator path uses it too).
    void on_json(std::string_view json, int64_t now_ns);
    void tick(int64_t now_ns);

    // A C-style sink for Framer::set_remote_sink (context = the channel, time = now).
    static void sink(void* channel, const uint8_t* message, size_t size);

  private:
    void push_events();

    mutable std::mutex mutex_;
    RequestTracker tracker_;
    std::deque<Outgoing> outbox_;
    struct Queued {
        uint64_t seq;
        RemoteEvent event;
    };
    std::deque<Queued> replies_, notifies_;
    std::vector<RemoteEvent> scratch_;
    uint64_t seq_ = 0, replies_dropped_ = 0, notifies_dropped_ = 0;
};

} // namespace axis
