// What the receive thread reads from: one interface for every kind of session, so that
// Receiver keeps only the thread and its life cycle and runs one loop (wait, read, send) whatever
// feeds it. net/ implements it for the sockets (net/tcp_source.h, net/udp_source.h) and for a
// stage's relay packets (net/relay_source.h); sim/ implements it for the simulator and capture
// playback (sim/simulated_source.h), so net/ does not depend on what plays.
//
// Thread note: a source is made and opened by Receiver::start() on the owner thread; begin(),
// wait(), read(), send() and end() are then called on the receiver's network thread, and close()
// on the owner thread after that thread has ended.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace axis {

class RemoteChannel;
class Socket;

// The longest a source's wait() sleeps: bounds how late stale avatars, timeouts and the ticks
// are seen when nothing arrives (stop() wakes it at once through the wake-up socket).
constexpr int kMaxWaitMs = 50;

// A poll timeout that ends at `deadline_ns` (rounded up), at most kMaxWaitMs.
inline int wait_ms(int64_t now_ns, int64_t deadline_ns) {
    constexpr int64_t kMs = 1000000;
    if (deadline_ns <= now_ns) {
        return 0;
    }
    return int(std::min<int64_t>((deadline_ns - now_ns + kMs - 1) / kMs, kMaxWaitMs));
}

// Where a source puts what it read: the receiver's framing, capture and events. Network thread.
class ByteSink {
  public:
    // Bytes read at now_ns, from the UDP sender (ipv4, port), each of which keeps its own framer,
    // or with both 0 from the one stream of a connection (or a simulator's).
    virtual void on_bytes(const uint8_t* data, size_t size, int64_t now_ns, uint32_t ipv4, uint16_t port) = 0;
    // A new connection: its bytes do not continue the last one's, so a half frame left at the
    // disconnect is dropped, not spliced onto the new stream (a capture marks the boundary too,
    // so that its readers do the same).
    virtual void on_new_stream(int64_t now_ns) = 0;
    // Counted, and a Connected event saying to what.
    virtual void on_connected(std::string_view what, int64_t now_ns) = 0;
    // Counted, and a Disconnected event saying why; an empty `why` counts it without an event (a
    // session whose owner stopped it, which it knows already).
    virtual void on_disconnected(std::string_view why, int64_t now_ns) = 0;
    // An Error event (a connection attempt that failed).
    virtual void on_error(std::string_view text, int64_t now_ns) = 0;

  protected:
    ~ByteSink() = default;
};

class ByteSource {
  public:
    virtual ~ByteSource() = default;

    // Owner thread, in Receiver::start(): takes hold of what the session reads (UDP binds its
    // port here, so a taken port fails start()), false with the reason. A source that its factory
    // opened already (ReceiverConfig::source) has nothing left to do.
    virtual bool open(std::string* error) = 0;
    // Owner thread after open(): whether the session counts as connected from the start (a bound
    // UDP port, an open simulator) rather than once a connection or a roster arrives.
    virtual bool connected() const = 0;
    // UDP: the bound local port (useful with port 0). 0 otherwise.
    virtual uint16_t bound_port() const { return 0; }

    // Network thread, once before the first wait(): the session begins (its Connected event, a
    // TCP source's first connection attempt).
    virtual void begin(ByteSink& sink, int64_t now_ns) = 0;
    // Network thread: sleeps until bytes arrive, a time of the source's own falls due (a reply, a
    // simulated frame, a reconnect, a timeout) or `wake` becomes readable, and at most kMaxWaitMs.
    // True when `wake` is readable (the caller drains it).
    virtual bool wait(const Socket& wake, int64_t now_ns) = 0;
    // Network thread: handles what is ready, its bytes into `sink`. Bounded work per call whatever
    // a peer sends; looks at `stop` between reads so that stop() stays prompt.
    virtual void read(ByteSink& sink, const std::atomic<bool>& stop) = 0;
    // Network thread: the remote-control requests `remote` has queued, sent to Axis Studio (TCP:
    // up the connection; UDP: to the configured address; simulated: to the source's own Axis
    // Studio), or failed there with the reason. A source that cannot send leaves them queued
    // (they report "no reply" when they time out).
    virtual void send(RemoteChannel& remote, int64_t now_ns) = 0;
    // Network thread, once stop() was asked for: a session still connected ends here.
    virtual void end(ByteSink& sink, int64_t now_ns) = 0;
    // Owner thread, after the network thread ended: releases what open() took and finishes what
    // the source holds open (a take still recording ends complete).
    virtual void close() = 0;
};

// Opens a fresh source for each session (each Receiver::start), or says why it cannot.
using ByteSourceFactory = std::function<std::unique_ptr<ByteSource>(std::string* error)>;

} // namespace axis
