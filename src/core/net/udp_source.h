// The UDP session (Transport::Udp): binds host:port locally and takes datagrams from any sender,
// each sender framed apart (the receiver's sender table). Remote-control requests are datagrams
// to the configured Axis Studio address (ReceiverConfig::command_host).
#pragma once

#include "core/net/byte_source.h"
#include "core/net/receiver_config.h"
#include "core/net/socket.h"

#include <cstdint>
#include <memory>
#include <string>

namespace axis {

class UdpSource final : public ByteSource {
  public:
    explicit UdpSource(const ReceiverConfig& config) : cfg_(config) {}

    // Owner thread: binds the port, so a port in use fails Receiver::start() at once.
    bool open(std::string* error) override;
    bool connected() const override { return true; } // bound: it takes whatever comes
    uint16_t bound_port() const override { return bound_port_; }
    void begin(ByteSink& sink, int64_t now_ns) override;
    bool wait(const Socket& wake, int64_t now_ns) override;
    void read(ByteSink& sink, const std::atomic<bool>& stop) override;
    void send(RemoteChannel& remote, int64_t now_ns) override;
    void end(ByteSink&, int64_t) override {} // nothing was connected that could end
    void close() override { sock_.close(); }

  private:
    ReceiverConfig cfg_;
    Socket sock_;
    uint16_t bound_port_ = 0;
    Endpoint command_to_; // Axis Studio's address (port 0: none configured)
    bool readable_ = false;
    std::unique_ptr<uint8_t[]> buffer_;
};

} // namespace axis
