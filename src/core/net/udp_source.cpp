#include "udp_source.h"

#include "core/base/clock.h"
#include "core/remote/remote_channel.h"

namespace axis {

namespace {

constexpr size_t kReadBuffer = 1 << 16; // the largest datagram

} // namespace

bool UdpSource::open(std::string* error) {
    Endpoint local;
    if (!resolve_host(cfg_.host.empty() ? "0.0.0.0" : cfg_.host, cfg_.port, local, error)) {
        return false;
    }
    // Every address: IPv6 senders too, on one dual-stack socket where the system has IPv6.
    const bool any = !local.is_v6 && local.ipv4 == 0;
    if (!(any && sock_.open_dual_stack(Socket::Type::Udp)) &&
        !sock_.open(Socket::Type::Udp, error, local.is_v6)) {
        return false;
    }
    sock_.set_receive_buffer(8 << 20);
    if (!sock_.bind(local, error)) {
        sock_.close();
        return false;
    }
    bound_port_ = sock_.local_endpoint().port;
    if (!cfg_.command_host.empty() &&
        !resolve_host(cfg_.command_host, cfg_.command_port, command_to_, error)) {
        sock_.close();
        return false;
    }
    buffer_.reset(new uint8_t[kReadBuffer]);
    return true;
}

void UdpSource::begin(ByteSink& sink, int64_t now_ns) {
    sink.on_connected("udp " + sock_.local_endpoint().to_string(), now_ns);
}

bool UdpSource::wait(const Socket& wake, int64_t) {
    PollItem items[2];
    items[0].socket = &wake;
    items[0].want_read = true;
    items[1].socket = &sock_;
    items[1].want_read = true;
    poll_sockets(items, 2, kMaxWaitMs);
    readable_ = items[1].readable;
    return items[0].readable;
}

void UdpSource::read(ByteSink& sink, const std::atomic<bool>& stop) {
    if (!readable_) {
        return;
    }
    readable_ = false;
    for (int i = 0; i < 256 && !stop.load(std::memory_order_relaxed); ++i) {
        Endpoint from;
        long n = sock_.recv_from(buffer_.get(), kReadBuffer, &from);
        if (n <= 0) {
            break;
        }
        sink.on_bytes(buffer_.get(), size_t(n), monotonic_ns(), from.ipv4, from.port);
    }
}

void UdpSource::send(RemoteChannel& remote, int64_t now) {
    RemoteChannel::Outgoing out;
    while (remote.take_outgoing(out)) {
        if (command_to_.port == 0) {
            remote.fail(out.index, "no Axis Studio address for UDP commands (command_host)", now);
        } else if (sock_.send_to(out.bytes.data(), out.bytes.size(), command_to_) != long(out.bytes.size())) {
            remote.fail(out.index,
                        "UDP send to " + command_to_.to_string() + " failed: " + last_socket_error(), now);
        }
    }
}

} // namespace axis
