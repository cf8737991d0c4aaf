#include "tcp_source.h"

#include "core/base/clock.h"
#include "core/remote/remote_channel.h"

#include <algorithm>

namespace axis {

namespace {

constexpr size_t kReadBuffer = 1 << 16;
constexpr int64_t kMs = 1000000;

} // namespace

TcpSource::TcpSource(const ReceiverConfig& config)
    : cfg_(config),
      target_((config.host.find(':') != std::string::npos ? "[" + config.host + "]" : config.host) + ":" +
              std::to_string(config.port)),
      backoff_ms_(config.reconnect_min_ms) {}

bool TcpSource::open(std::string* error) {
    if (cfg_.port == 0) {
        if (error) {
            *error = "TCP needs a server port";
        }
        return false;
    }
    buffer_.reset(new uint8_t[kReadBuffer]);
    command_out_.reserve(1 << 16);
    return true;
}

void TcpSource::begin(ByteSink& sink, int64_t now_ns) {
    try_connect(sink, now_ns);
}

void TcpSource::try_connect(ByteSink& sink, int64_t now) {
    if (state_ != State::Idle || now < retry_at_) {
        return;
    }
    Endpoint ep;
    std::string error;
    if (!resolve_host(cfg_.host, cfg_.port, ep, &error) || !sock_.open(Socket::Type::Tcp, &error, ep.is_v6)) {
        fail(sink, error, now);
        return;
    }
    sock_.set_receive_buffer(1 << 20);
    switch (sock_.connect(ep, &error)) {
    case Socket::ConnectResult::Connected:
        on_connect(sink, now);
        break;
    case Socket::ConnectResult::InProgress:
        state_ = State::Connecting;
        deadline_ = now + int64_t(std::max(1, cfg_.connect_timeout_ms)) * kMs;
        break;
    case Socket::ConnectResult::Failed:
        fail(sink, "connect to " + target_ + ": " + error, now);
        break;
    }
}

void TcpSource::on_connect(ByteSink& sink, int64_t now) {
    state_ = State::Connected;
    last_rx_ = now;
    sock_.set_no_delay(true);
    sink.on_new_stream(now);
    sink.on_connected(target_, now);
    last_error_.clear();
    backoff_ms_ = cfg_.reconnect_min_ms;
}

void TcpSource::fail(ByteSink& sink, const std::string& why, int64_t now) {
    sock_.close();
    command_out_.clear(); // its requests report "no reply" when they time out
    command_out_sent_ = 0;
    if (state_ == State::Connected) {
        sink.on_disconnected(why, now);
        last_error_.clear();
        backoff_ms_ = cfg_.reconnect_min_ms;
    } else if (why != last_error_) {
        last_error_ = why;
        sink.on_error(why, now);
    }
    state_ = State::Idle;
    retry_at_ = now + int64_t(backoff_ms_) * kMs;
    backoff_ms_ = std::min(backoff_ms_ * 2, cfg_.reconnect_max_ms); // clamped: 1..reconnect_max_ms
}

bool TcpSource::wait(const Socket& wake, int64_t now) {
    PollItem items[2];
    items[0].socket = &wake;
    items[0].want_read = true;
    size_t count = 1;
    int64_t wake_at = now + kMaxWaitMs * kMs;
    if (state_ == State::Connecting) {
        items[1].socket = &sock_;
        items[1].want_write = true;
        count = 2;
        wake_at = std::min(wake_at, deadline_);
    } else if (state_ == State::Connected) {
        items[1].socket = &sock_;
        items[1].want_read = true;
        items[1].want_write = !command_out_.empty();
        count = 2;
        if (cfg_.inactivity_timeout_ms > 0) {
            wake_at = std::min(wake_at, last_rx_ + int64_t(cfg_.inactivity_timeout_ms) * kMs);
        }
    } else {
        wake_at = std::min(wake_at, retry_at_);
    }
    poll_sockets(items, count, wait_ms(now, wake_at));
    readable_ = items[1].readable;
    writable_ = items[1].writable;
    failed_ = items[1].failed;
    return items[0].readable;
}

void TcpSource::read(ByteSink& sink, const std::atomic<bool>& stop) {
    int64_t now = monotonic_ns();
    if (state_ == State::Connecting) {
        if (writable_ || failed_) {
            std::string error;
            if (sock_.finish_connect(&error)) {
                on_connect(sink, now);
            } else {
                fail(sink, "connect to " + target_ + ": " + error, now);
            }
        } else if (now >= deadline_) {
            fail(sink, "connect to " + target_ + ": timed out", now);
        }
    } else if (state_ == State::Connected) {
        if (readable_ || failed_) {
            // Bounded so that a flood cannot starve stop() or the stale checks; each read is at
            // most kReadBuffer bytes of linear-time framing, and stop() is looked at between reads.
            for (int i = 0; i < 64 && !stop.load(std::memory_order_relaxed); ++i) {
                long n = sock_.recv(buffer_.get(), kReadBuffer);
                if (n > 0) {
                    now = monotonic_ns();
                    last_rx_ = now;
                    sink.on_bytes(buffer_.get(), size_t(n), now, 0, 0);
                    if (size_t(n) < kReadBuffer) {
                        break;
                    }
                } else if (n == 0) {
                    fail(sink, "connection to " + target_ + " closed by the server", now);
                    break;
                } else if (n == kIoError) {
                    fail(sink, "connection to " + target_ + ": " + last_socket_error(), now);
                    break;
                } else {
                    break;
                }
            }
        }
        if (state_ == State::Connected && cfg_.inactivity_timeout_ms > 0 &&
            now - last_rx_ >= int64_t(cfg_.inactivity_timeout_ms) * kMs) {
            fail(sink,
                 "no data from " + target_ + " for " + std::to_string(cfg_.inactivity_timeout_ms) + " ms",
                 now);
        }
    }
    readable_ = writable_ = failed_ = false;
    // After a failure, the next attempt once its backoff has passed (wait() woke up for it).
    try_connect(sink, now);
}

// Queues what the main thread asked for and pushes it into the socket. Without a connection the
// requests fail at once (while connecting they wait).
void TcpSource::send(RemoteChannel& remote, int64_t now) {
    RemoteChannel::Outgoing out;
    if (state_ != State::Connected) {
        if (state_ != State::Connecting) {
            while (remote.take_outgoing(out)) {
                remote.fail(out.index, "not connected to Axis Studio", now);
            }
        }
        return;
    }
    while (command_out_.size() < (1 << 16) && remote.take_outgoing(out)) {
        command_out_.insert(command_out_.end(), out.bytes.begin(), out.bytes.end());
    }
    while (command_out_sent_ < command_out_.size()) {
        long n = sock_.send(command_out_.data() + command_out_sent_, command_out_.size() - command_out_sent_);
        if (n <= 0) {
            break; // would block (wait() polls for writable) or an error the read side reports
        }
        command_out_sent_ += size_t(n);
    }
    if (command_out_sent_ == command_out_.size()) {
        command_out_.clear();
        command_out_sent_ = 0;
    }
}

void TcpSource::end(ByteSink& sink, int64_t now) {
    if (state_ == State::Connected) {
        sink.on_disconnected("stopped", now);
    }
}

void TcpSource::close() {
    sock_.close();
    state_ = State::Idle;
}

} // namespace axis
