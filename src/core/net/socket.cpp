#include "socket.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#ifdef _WIN32
#ifndef WIN32_LEAN_AND_MEAN
#define WIN32_LEAN_AND_MEAN
#endif
#include <winsock2.h>
#include <ws2tcpip.h>
#ifdef _MSC_VER
#pragma comment(lib, "ws2_32") // mingw links it from src/godot/SCsub (LIBS=ws2_32)
#endif
using socklen_t = int;
using pollfd_t = WSAPOLLFD;
#else
#include <arpa/inet.h>
#include <cerrno>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
using pollfd_t = struct pollfd;
#endif

namespace axis {

namespace {

#ifdef _WIN32
using native_t = SOCKET;
native_t native(intptr_t h) {
    return native_t(h);
}
bool would_block() {
    int e = WSAGetLastError();
    return e == WSAEWOULDBLOCK || e == WSAEINPROGRESS;
}
bool in_progress() {
    return WSAGetLastError() == WSAEWOULDBLOCK;
}
int close_native(native_t s) {
    return closesocket(s);
}
constexpr int kSendFlags = 0;

// Winsock needs WSAStartup before the first socket; once per process is enough.
struct WinsockInit {
    bool ok;
    WinsockInit() {
        WSADATA data;
        ok = WSAStartup(MAKEWORD(2, 2), &data) == 0;
    }
};
bool ensure_startup() {
    static WinsockInit init;
    return init.ok;
}
#else
using native_t = int;
native_t native(intptr_t h) {
    return native_t(h);
}
bool would_block() {
    return errno == EAGAIN || errno == EWOULDBLOCK;
}
bool in_progress() {
    return errno == EINPROGRESS;
}
int close_native(native_t s) {
    return ::close(s);
}
constexpr int kSendFlags = MSG_NOSIGNAL; // a closed peer is an error code, not a SIGPIPE
bool ensure_startup() {
    return true;
}
#endif

// Both families in one buffer; the length says which.
struct SockAddr {
    sockaddr_storage storage;
    socklen_t size;
    sockaddr* get() { return reinterpret_cast<sockaddr*>(&storage); }
};

// `v6_socket`: an IPv4 endpoint is written as its v4-mapped IPv6 address (::ffff:a.b.c.d).
SockAddr to_sockaddr(const Endpoint& e, bool v6_socket = false) {
    SockAddr a;
    std::memset(&a.storage, 0, sizeof a.storage);
    if (e.is_v6 || v6_socket) {
        sockaddr_in6* sa = reinterpret_cast<sockaddr_in6*>(&a.storage);
        sa->sin6_family = AF_INET6;
        sa->sin6_port = htons(e.port);
        if (e.is_v6) {
            std::memcpy(&sa->sin6_addr, e.ipv6, 16);
        } else if (e.ipv4 != 0) { // 0.0.0.0 stays "::", every address of both families
            uint8_t* b = reinterpret_cast<uint8_t*>(&sa->sin6_addr);
            b[10] = b[11] = 0xFF;
            b[12] = uint8_t(e.ipv4 >> 24);
            b[13] = uint8_t(e.ipv4 >> 16);
            b[14] = uint8_t(e.ipv4 >> 8);
            b[15] = uint8_t(e.ipv4);
        }
        a.size = sizeof(sockaddr_in6);
    } else {
        sockaddr_in* sa = reinterpret_cast<sockaddr_in*>(&a.storage);
        sa->sin_family = AF_INET;
        sa->sin_port = htons(e.port);
        sa->sin_addr.s_addr = htonl(e.ipv4);
        a.size = sizeof(sockaddr_in);
    }
    return a;
}

Endpoint from_sockaddr(const sockaddr_storage& storage) {
    Endpoint e;
    if (storage.ss_family == AF_INET6) {
        const sockaddr_in6& sa = reinterpret_cast<const sockaddr_in6&>(storage);
        const uint8_t* b = reinterpret_cast<const uint8_t*>(&sa.sin6_addr);
        static const uint8_t kMapped[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xFF, 0xFF};
        if (std::memcmp(b, kMapped, 12) == 0) {
            // An IPv4 peer of a dual-stack socket: the same endpoint as on an IPv4 socket.
            e.ipv4 = uint32_t(b[12]) << 24 | uint32_t(b[13]) << 16 | uint32_t(b[14]) << 8 | b[15];
            e.port = ntohs(sa.sin6_port);
            return e;
        }
        e.is_v6 = true;
        std::memcpy(e.ipv6, &sa.sin6_addr, 16);
        e.port = ntohs(sa.sin6_port);
        // FNV-1a over the 16 bytes: the key of this sender in (ipv4, port) tables.
        uint32_t h = 2166136261u;
        for (uint8_t b : e.ipv6) {
            h = (h ^ b) * 16777619u;
        }
        e.ipv4 = h;
        return e;
    }
    const sockaddr_in& sa = reinterpret_cast<const sockaddr_in&>(storage);
    e.ipv4 = ntohl(sa.sin_addr.s_addr);
    e.port = ntohs(sa.sin_port);
    return e;
}

void set_error(std::string* error, const char* what) {
    if (error) {
        *error = std::string(what) + ": " + last_socket_error();
    }
}

} // namespace

std::string last_socket_error() {
#ifdef _WIN32
    int code = WSAGetLastError();
    char buf[256] = {};
    FormatMessageA(FORMAT_MESSAGE_FROM_SYSTEM | FORMAT_MESSAGE_IGNORE_INSERTS, nullptr, DWORD(code), 0, buf,
                   sizeof buf, nullptr);
    std::string text(buf);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) {
        text.pop_back();
    }
    return text.empty() ? "socket error " + std::to_string(code) : text;
#else
    return std::strerror(errno);
#endif
}

bool operator==(const Endpoint& a, const Endpoint& b) {
    return a.is_v6 == b.is_v6 && a.ipv4 == b.ipv4 && a.port == b.port &&
           (!a.is_v6 || std::memcmp(a.ipv6, b.ipv6, 16) == 0);
}

std::string Endpoint::to_string() const {
    char buf[80];
    if (is_v6) {
        char text[64] = {};
        inet_ntop(AF_INET6, ipv6, text, sizeof text);
        std::snprintf(buf, sizeof buf, "[%s]:%u", text, unsigned(port));
        return buf;
    }
    std::snprintf(buf, sizeof buf, "%u.%u.%u.%u:%u", ipv4 >> 24, (ipv4 >> 16) & 255, (ipv4 >> 8) & 255,
                  ipv4 & 255, unsigned(port));
    return buf;
}

bool resolve_host(const std::string& name, uint16_t port, Endpoint& out, std::string* error) {
    if (!ensure_startup()) {
        set_error(error, "WSAStartup");
        return false;
    }
    const std::string host =
        name.size() > 2 && name.front() == '[' && name.back() == ']' ? name.substr(1, name.size() - 2) : name;
    out = Endpoint{};
    in_addr addr;
    if (inet_pton(AF_INET, host.c_str(), &addr) == 1) {
        out.ipv4 = ntohl(addr.s_addr);
        out.port = port;
        return true;
    }
    in6_addr addr6;
    if (inet_pton(AF_INET6, host.c_str(), &addr6) == 1) {
        sockaddr_storage st;
        std::memset(&st, 0, sizeof st);
        st.ss_family = AF_INET6;
        std::memcpy(&reinterpret_cast<sockaddr_in6&>(st).sin6_addr, &addr6, 16);
        out = from_sockaddr(st);
        out.port = port;
        return true;
    }
    addrinfo hints;
    std::memset(&hints, 0, sizeof hints);
    hints.ai_family = AF_UNSPEC;
    addrinfo* list = nullptr;
    if (getaddrinfo(host.c_str(), nullptr, &hints, &list) != 0 || !list) {
        if (error) {
            *error = "cannot resolve host '" + host + "'";
        }
        return false;
    }
    const addrinfo* pick = list;
    for (const addrinfo* a = list; a; a = a->ai_next) {
        if (a->ai_family == AF_INET) {
            pick = a; // IPv4 first: what every earlier version connected to
            break;
        }
    }
    sockaddr_storage st;
    std::memset(&st, 0, sizeof st);
    std::memcpy(&st, pick->ai_addr, std::min<size_t>(pick->ai_addrlen, sizeof st));
    out = from_sockaddr(st);
    out.port = port;
    freeaddrinfo(list);
    return true;
}

bool parse_host_port(const std::string& text, std::string& host, uint16_t& port) {
    size_t colon = text.rfind(':');
    if (colon == std::string::npos || colon + 1 >= text.size()) {
        return false;
    }
    unsigned long p = 0;
    for (size_t i = colon + 1; i < text.size(); ++i) {
        if (text[i] < '0' || text[i] > '9') {
            return false;
        }
        p = p * 10 + unsigned(text[i] - '0');
        if (p > 65535) {
            return false;
        }
    }
    host = colon ? text.substr(0, colon) : "127.0.0.1";
    if (host.size() > 2 && host.front() == '[' && host.back() == ']') {
        host = host.substr(1, host.size() - 2); // "[::1]:7001"
    } else if (host.find(':') != std::string::npos) {
        return false; // "::1:7001" is ambiguous: IPv6 with a port takes brackets
    }
    port = uint16_t(p);
    return true;
}

Socket& Socket::operator=(Socket&& other) noexcept {
    if (this != &other) {
        close();
        handle_ = other.handle_;
        ipv6_ = other.ipv6_;
        other.handle_ = kInvalid;
    }
    return *this;
}

bool Socket::open(Type type, std::string* error, bool ipv6) {
    close();
    if (!ensure_startup()) {
        set_error(error, "WSAStartup");
        return false;
    }
    native_t s = ::socket(ipv6 ? AF_INET6 : AF_INET, type == Type::Tcp ? SOCK_STREAM : SOCK_DGRAM,
                          type == Type::Tcp ? IPPROTO_TCP : IPPROTO_UDP);
#ifdef _WIN32
    if (s == INVALID_SOCKET) {
        set_error(error, "socket");
        return false;
    }
    u_long on = 1;
    ioctlsocket(s, FIONBIO, &on);
#else
    if (s < 0) {
        set_error(error, "socket");
        return false;
    }
    fcntl(s, F_SETFL, fcntl(s, F_GETFL, 0) | O_NONBLOCK);
    fcntl(s, F_SETFD, FD_CLOEXEC);
#endif
    handle_ = intptr_t(s);
    ipv6_ = ipv6;
    return true;
}

bool Socket::open_dual_stack(Type type, std::string* error) {
    if (!open(type, error, true)) {
        return false;
    }
    int off = 0; // Windows defaults to IPv6 only
    if (setsockopt(native(handle_), IPPROTO_IPV6, IPV6_V6ONLY, reinterpret_cast<const char*>(&off),
                   sizeof off) != 0) {
        set_error(error, "dual-stack socket");
        close();
        return false;
    }
    return true;
}

void Socket::close() {
    if (handle_ != kInvalid) {
        close_native(native(handle_));
        handle_ = kInvalid;
    }
}

Socket::ConnectResult Socket::connect(const Endpoint& to, std::string* error) {
    SockAddr sa = to_sockaddr(to, ipv6_);
    if (::connect(native(handle_), sa.get(), sa.size) == 0) {
        return ConnectResult::Connected;
    }
    if (in_progress()) {
        return ConnectResult::InProgress;
    }
    set_error(error, "connect");
    return ConnectResult::Failed;
}

bool Socket::finish_connect(std::string* error) {
    int code = 0;
    socklen_t len = sizeof code;
    if (getsockopt(native(handle_), SOL_SOCKET, SO_ERROR, reinterpret_cast<char*>(&code), &len) != 0) {
        set_error(error, "connect");
        return false;
    }
    if (code != 0) {
#ifdef _WIN32
        WSASetLastError(code);
#else
        errno = code;
#endif
        set_error(error, "connect");
        return false;
    }
    return true;
}

bool Socket::bind(const Endpoint& local, std::string* error) {
    SockAddr sa = to_sockaddr(local, ipv6_);
    if (::bind(native(handle_), sa.get(), sa.size) != 0) {
        set_error(error, ("bind " + local.to_string()).c_str());
        return false;
    }
    return true;
}

bool Socket::listen(int backlog, std::string* error) {
    if (::listen(native(handle_), backlog) != 0) {
        set_error(error, "listen");
        return false;
    }
    return true;
}

Socket Socket::accept(Endpoint* peer) {
    sockaddr_storage sa;
    std::memset(&sa, 0, sizeof sa);
    socklen_t len = sizeof sa;
    native_t s = ::accept(native(handle_), reinterpret_cast<sockaddr*>(&sa), &len);
    Socket out;
#ifdef _WIN32
    if (s == INVALID_SOCKET) {
        return out;
    }
    u_long on = 1;
    ioctlsocket(s, FIONBIO, &on);
#else
    if (s < 0) {
        return out;
    }
    fcntl(s, F_SETFL, fcntl(s, F_GETFL, 0) | O_NONBLOCK);
    fcntl(s, F_SETFD, FD_CLOEXEC);
#endif
    out.handle_ = intptr_t(s);
    out.ipv6_ = ipv6_;
    if (peer) {
        *peer = from_sockaddr(sa);
    }
    return out;
}

Endpoint Socket::local_endpoint() const {
    sockaddr_storage sa;
    std::memset(&sa, 0, sizeof sa);
    socklen_t len = sizeof sa;
    getsockname(native(handle_), reinterpret_cast<sockaddr*>(&sa), &len);
    return from_sockaddr(sa);
}

void Socket::set_reuse_address(bool on) {
    int v = on ? 1 : 0;
    setsockopt(native(handle_), SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const char*>(&v), sizeof v);
}

void Socket::set_no_delay(bool on) {
    int v = on ? 1 : 0;
    setsockopt(native(handle_), IPPROTO_TCP, TCP_NODELAY, reinterpret_cast<const char*>(&v), sizeof v);
}

void Socket::set_receive_buffer(int bytes) {
    setsockopt(native(handle_), SOL_SOCKET, SO_RCVBUF, reinterpret_cast<const char*>(&bytes), sizeof bytes);
}

void Socket::set_send_buffer(int bytes) {
    setsockopt(native(handle_), SOL_SOCKET, SO_SNDBUF, reinterpret_cast<const char*>(&bytes), sizeof bytes);
}

long Socket::recv(void* data, size_t size) {
    long n = long(::recv(native(handle_), static_cast<char*>(data), int(size), 0));
    if (n >= 0) {
        return n;
    }
    return would_block() ? kIoWouldBlock : kIoError;
}

long Socket::send(const void* data, size_t size) {
    long n = long(::send(native(handle_), static_cast<const char*>(data), int(size), kSendFlags));
    if (n >= 0) {
        return n;
    }
    return would_block() ? kIoWouldBlock : kIoError;
}

long Socket::recv_from(void* data, size_t size, Endpoint* from) {
    sockaddr_storage sa;
    std::memset(&sa, 0, sizeof sa);
    socklen_t len = sizeof sa;
    long n = long(::recvfrom(native(handle_), static_cast<char*>(data), int(size), 0,
                             reinterpret_cast<sockaddr*>(&sa), &len));
    if (n >= 0) {
        if (from) {
            *from = from_sockaddr(sa);
        }
        return n;
    }
#ifdef _WIN32
    // A datagram larger than the buffer, or an ICMP port-unreachable from an earlier send_to:
    // neither makes the socket unusable.
    int e = WSAGetLastError();
    if (e == WSAEMSGSIZE) {
        return long(size);
    }
    if (e == WSAECONNRESET) {
        return kIoWouldBlock;
    }
#else
    if (errno == ECONNREFUSED) {
        return kIoWouldBlock;
    }
#endif
    return would_block() ? kIoWouldBlock : kIoError;
}

long Socket::send_to(const void* data, size_t size, const Endpoint& to) {
    SockAddr sa = to_sockaddr(to, ipv6_);
    long n = long(
        ::sendto(native(handle_), static_cast<const char*>(data), int(size), kSendFlags, sa.get(), sa.size));
    if (n >= 0) {
        return n;
    }
    return would_block() ? kIoWouldBlock : kIoError;
}

int poll_sockets(PollItem* items, size_t count, int timeout_ms) {
    pollfd_t fds[kMaxPollItems];
    if (count > kMaxPollItems) {
        count = kMaxPollItems;
    }
    for (size_t i = 0; i < count; ++i) {
        fds[i].fd = native(items[i].socket->handle());
        fds[i].events = short((items[i].want_read ? POLLIN : 0) | (items[i].want_write ? POLLOUT : 0));
        fds[i].revents = 0;
    }
#ifdef _WIN32
    int n = WSAPoll(fds, ULONG(count), timeout_ms);
#else
    int n;
    do {
        n = ::poll(fds, nfds_t(count), timeout_ms);
    } while (n < 0 && errno == EINTR);
#endif
    for (size_t i = 0; i < count; ++i) {
        short r = n > 0 ? fds[i].revents : 0;
        items[i].readable = (r & POLLIN) != 0;
        items[i].writable = (r & POLLOUT) != 0;
        items[i].failed = (r & (POLLERR | POLLHUP | POLLNVAL)) != 0;
    }
    return n;
}

bool Wakeup::open(std::string* error) {
    if (!socket_.open(Socket::Type::Udp, error)) {
        return false;
    }
    Endpoint loop{0x7f000001, 0};
    if (!socket_.bind(loop, error)) {
        return false;
    }
    self_ = socket_.local_endpoint();
    self_.ipv4 = 0x7f000001;
    return true;
}

void Wakeup::signal() {
    const char b = 1;
    socket_.send_to(&b, 1, self_);
}

void Wakeup::drain() {
    char buf[64];
    for (int i = 0; i < 64 && socket_.recv_from(buf, sizeof buf, nullptr) > 0; ++i) {
    }
}

} // namespace axis
