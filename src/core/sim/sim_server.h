// The simulator on the network, like Axis Studio: a TCP server that streams to every connected
// client and/or a UDP sender to one destination. One streaming thread (takes of StartRecored are
// written by a writer thread of their own, sim_commands.h); stop() joins promptly.
#pragma once

#include "core/sim/capture_source.h"
#include "core/sim/simulator_config.h"

#include <cstdint>
#include <memory>
#include <string>

namespace axis {

struct SimServerConfig {
    SimulatorConfig sim;
    bool tcp = true;
    std::string tcp_host = "127.0.0.1"; // listen address ("0.0.0.0": all interfaces)
    uint16_t tcp_port = 7001;           // 0: any free port, see SimServer::tcp_port()
    bool udp = false;
    std::string udp_host = "127.0.0.1"; // destination
    uint16_t udp_port = 7004;
    size_t udp_split = 0; // split datagrams above this size (Axis Neuron on macOS: 1024); 0: never
    int max_clients = 16;
    uint64_t max_batches = 0;       // stop after this many batches (0: run until stop())
    int wait_for_clients = 0;       // TCP: hold the stream until this many clients are connected
    size_t client_buffer = 4 << 20; // bytes queued for a slow client before it is dropped
    // Hold the stream while a client has client_buffer bytes queued, instead of dropping it (a
    // replay, whose schedule is the file's, not a live performance's).
    bool hold_slow_clients = false;
};

class SimServer {
  public:
    SimServer();
    ~SimServer();
    SimServer(const SimServer&) = delete;
    SimServer& operator=(const SimServer&) = delete;

    // Opens the source and binds the sockets before returning, so errors are immediate.
    bool start(const SimServerConfig& config, std::string* error = nullptr);
    void stop();
    bool running() const;
    // Waits until max_batches are sent (true) or timeout_ms passed (false).
    bool wait_finished(int timeout_ms);

    uint16_t tcp_port() const;
    // UDP: the local port the stream is sent from, where remote-control commands are answered
    // (bound on tcp_host). 0 without UDP.
    uint16_t udp_port() const;
    int clients() const;
    // TCP clients turned away because max_clients were connected (each told why, then closed).
    // Any thread; counted on the streaming thread.
    uint64_t clients_refused() const;
    uint64_t batches_sent() const;
    uint64_t bytes_sent() const;
    // When the last batch sent was due, nanoseconds after the stream started: the pacing the
    // sender followed (a capture at --speed 4 is paced over a quarter of its length).
    int64_t last_due_ns() const;
    // A capture source's damage, boundaries and incomplete frames. Thread note: read it after
    // stop() or wait_finished().
    CaptureSourceStats capture_stats() const;
    // The next line of the server's log (takes started, finished, failed, abandoned), oldest
    // first; false when there is none. Holds at most kMaxLogLines (older ones are counted).
    // Thread note: any thread.
    bool next_log(std::string& line);
    // Takes that ended incomplete (lost chunks, a write error, a blocked writer abandoned).
    // Thread note: read it after stop().
    uint64_t incomplete_takes() const;
    static constexpr size_t kMaxLogLines = 256;

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
};

} // namespace axis
