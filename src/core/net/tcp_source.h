// The TCP session (Transport::Tcp): connects to Axis Studio's broadcast server, reads the stream,
// and reconnects with a doubling backoff after a failure, a close or a silence longer than
// inactivity_timeout_ms. Remote-control requests go up the same connection.
#pragma once

#include "core/net/byte_source.h"
#include "core/net/receiver_config.h"
#include "core/net/socket.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace axis {

class TcpSource final : public ByteSource {
  public:
    // `config` is clamped (clamp_to_limits).
    explicit TcpSource(const ReceiverConfig& config);

    bool open(std::string* error) override; // owner thread: the settings only; connecting is the thread's
    bool connected() const override { return false; } // until the first connection
    void begin(ByteSink& sink, int64_t now_ns) override;
    bool wait(const Socket& wake, int64_t now_ns) override;
    void read(ByteSink& sink, const std::atomic<bool>& stop) override;
    void send(RemoteChannel& remote, int64_t now_ns) override;
    void end(ByteSink& sink, int64_t now_ns) override;
    void close() override;

  private:
    enum class State { Idle, Connecting, Connected };

    // Network thread, all of them.
    void try_connect(ByteSink& sink, int64_t now_ns);
    void on_connect(ByteSink& sink, int64_t now_ns);
    void fail(ByteSink& sink, const std::string& why, int64_t now_ns);

    ReceiverConfig cfg_;
    std::string target_; // "host:port", "[v6]:port"
    State state_ = State::Idle;
    Socket sock_;
    int64_t retry_at_ = 0, deadline_ = 0, last_rx_ = 0;
    int backoff_ms_ = 0;
    std::string last_error_; // suppresses repeats of the same connect error
    bool readable_ = false, writable_ = false, failed_ = false; // what the last wait() saw
    std::unique_ptr<uint8_t[]> buffer_;
    std::vector<uint8_t> command_out_; // bytes of commands not yet accepted by the socket
    size_t command_out_sent_ = 0;
};

} // namespace axis
