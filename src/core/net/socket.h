// The only place that knows about BSD sockets or Winsock: a small move-only IPv4/IPv6 socket, a poll
// over several of them, and a wake-up socket that lets another thread interrupt a poll.
// Every platform #ifdef lives in socket.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace axis {

struct Endpoint {
    // IPv4: host byte order, 127.0.0.1 = 0x7f000001. IPv6: a 32-bit fold of the address, so that
    // tables keyed by (ipv4, port) (UDP senders, capture chunks) keep IPv6 senders apart too.
    uint32_t ipv4 = 0;
    uint16_t port = 0;
    bool is_v6 = false;
    uint8_t ipv6[16] = {}; // network order, when is_v6

    std::string to_string() const; // "127.0.0.1:7001", "[::1]:7001"
    friend bool operator==(const Endpoint& a, const Endpoint& b);
    friend bool operator!=(const Endpoint& a, const Endpoint& b) { return !(a == b); }
};

// "127.0.0.1", "::1", "[::1]", "localhost", "0.0.0.0", "::" or a host name (its first address,
// IPv4 preferred).
bool resolve_host(const std::string& host, uint16_t port, Endpoint& out, std::string* error = nullptr);
// "host:port" or "[ipv6]:port" (port required); the host is returned without brackets.
bool parse_host_port(const std::string& text, std::string& host, uint16_t& port);

// recv/send results other than a byte count.
constexpr long kIoWouldBlock = -1;
constexpr long kIoError = -2;

class Socket {
  public:
    enum class Type { Tcp, Udp };
    enum class ConnectResult { Connected, InProgress, Failed };

    Socket() = default;
    ~Socket() { close(); }
    Socket(Socket&& other) noexcept : handle_(other.handle_), ipv6_(other.ipv6_) { other.handle_ = kInvalid; }
    Socket& operator=(Socket&& other) noexcept;
    Socket(const Socket&) = delete;
    Socket& operator=(const Socket&) = delete;

    // A new non-blocking socket of the family of the endpoints it will be used with.
    bool open(Type type, std::string* error = nullptr, bool ipv6 = false);
    // An IPv6 socket that also takes IPv4 (dual stack), e.g. to receive UDP from both families on
    // one port; IPv4 peers read as IPv4 endpoints. False where the system has no IPv6.
    bool open_dual_stack(Type type, std::string* error = nullptr);
    bool valid() const { return handle_ != kInvalid; }
    void close();

    ConnectResult connect(const Endpoint& to, std::string* error = nullptr);
    // After an InProgress connect became writable: did it succeed?
    bool finish_connect(std::string* error = nullptr);
    bool bind(const Endpoint& local, std::string* error = nullptr);
    bool listen(int backlog, std::string* error = nullptr);
    // A non-blocking accepted socket, or an invalid one when nobody is waiting.
    Socket accept(Endpoint* peer = nullptr);
    Endpoint local_endpoint() const;

    void set_reuse_address(bool on);
    void set_no_delay(bool on);
    void set_receive_buffer(int bytes);
    void set_send_buffer(int bytes);

    // Byte count, 0 when a TCP peer closed, kIoWouldBlock or kIoError.
    long recv(void* data, size_t size);
    long send(const void* data, size_t size);
    long recv_from(void* data, size_t size, Endpoint* from);
    long send_to(const void* data, size_t size, const Endpoint& to);

    intptr_t handle() const { return handle_; }

  private:
    static constexpr intptr_t kInvalid = -1;
    intptr_t handle_ = kInvalid;
    bool ipv6_ = false; // IPv4 endpoints go as v4-mapped addresses (dual stack)
};

struct PollItem {
    const Socket* socket = nullptr;
    bool want_read = false;
    bool want_write = false;
    // results
    bool readable = false;
    bool writable = false;
    bool failed = false; // error or hang-up
};

constexpr size_t kMaxPollItems = 64;

// Waits up to timeout_ms (0: just look, <0: forever) for any item. Returns how many are ready,
// or -1 on error. Never waits for more than kMaxPollItems items.
int poll_sockets(PollItem* items, size_t count, int timeout_ms);

// A UDP socket on 127.0.0.1 that sends to itself: signal() from any thread makes a poll that
// includes socket() return at once. Works the same on POSIX and Windows (no pipes there).
class Wakeup {
  public:
    bool open(std::string* error = nullptr);
    void signal();
    void drain();
    const Socket& socket() const { return socket_; }

  private:
    Socket socket_;
    Endpoint self_;
};

// Text of the last socket error of this thread ("Connection refused").
std::string last_socket_error();

} // namespace axis
