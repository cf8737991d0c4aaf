// The Axis Studio simulator as a plain class: it produces the bytes Axis Studio would send,
// batch by batch with the time each batch is due. No sockets here: the Receiver's Simulated
// transport feeds the batches straight into its framer, and SimServer sends them over TCP/UDP.
//
// Generated sources are deterministic: frame `tick` of avatar `a` depends only on the config,
// so a test can rebuild exactly what was sent with bvh_frame()/calc_frame().
#pragma once

#include "core/protocol/bone_table.h"
#include "core/protocol/bvh_frame.h"
#include "core/protocol/calc_frame.h"
#include "core/sim/capture_source.h"
#include "core/sim/simulator_config.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace axis {

struct SimPacket {
    uint32_t offset = 0; // into SimBatch::bytes
    uint32_t size = 0;
};

struct SimBatch {
    int64_t due_ns = 0; // when to send it, nanoseconds after the simulator started
    std::vector<uint8_t> bytes;
    // One per frame (UDP sends one datagram per packet); for a capture, one per datagram that
    // holds only whole frames (see Simulator::next).
    std::vector<SimPacket> packets;
    uint32_t source_ipv4 = 0; // capture source: the original sender of this chunk
    uint16_t source_port = 0;
};

class Simulator {
  public:
    Simulator();
    ~Simulator();
    Simulator(const Simulator&) = delete;
    Simulator& operator=(const Simulator&) = delete;

    // Loads the source (BVH file, capture) and prepares every buffer. False with a message.
    bool open(const SimulatorConfig& config, std::string* error = nullptr);
    // The next batch: one frame per avatar for generated sources (a BVH then a Calc frame each
    // with config.with_calc), one CapturePiece for captures: one sender's whole frames.
    // False when a non-looping source has ended. Never allocates once warm.
    bool next(SimBatch& out);
    const SimulatorConfig& config() const;
    uint64_t tick() const; // batches produced so far (generated sources)

    // The frame of avatar `avatar` at step `tick`, exactly as next() encodes it (BVH kinds).
    void bvh_frame(int avatar, uint64_t tick, BvhFrame& out) const;
    // The same for Calc.
    void calc_frame(int avatar, uint64_t tick, CalcFrame& out) const;
    // What Calc sends for an Axis Neuron skeleton: Axis Neuron's own Calc frame (0x88FF).
    void legacy_calc_frame(int avatar, uint64_t tick, LegacyCalcFrame& out) const;
    std::string avatar_name(int avatar) const;
    // Capture source: damage, boundaries, incomplete frames dropped, read errors so far.
    const CaptureSourceStats& capture_stats() const;
    // Axis Studio's "back to origin" (remote command ZeroPosition): from the next frame on, the
    // Hips of the avatars called `name` (all when empty) are shifted so that they stand over
    // the origin now, and move on from there.
    void zero_position(const std::string& name);
    // The skeleton of the stream: Axis Neuron when streaming an Axis Neuron file (Spine3),
    // Axis Studio otherwise.
    SkeletonKind skeleton() const;

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
};

} // namespace axis
