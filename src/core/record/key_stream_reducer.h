// KeyStreamReducer: reduce_keys() one key at a time, for takes of any length. It keeps the keys it
// has decided on plus a window (the keys since the last kept one), so a take holds what it will
// save, not every frame. Its decisions are those of reduce_keys() on the same keys: the greedy
// search from each kept key (galloping, then bisection) runs as a resumable state machine that
// probes a key only once the keys it needs have arrived, and the end of the track (which
// reduce_keys clamps to) is only assumed in end_segment().
//
//   axis::KeyStreamReducer<axis::RotationKey> r;
//   r.begin(0.1f);                  // the bound (degrees or metres); <= 0 keeps every key
//   each frame: r.push({time, value});
//   r.end_segment();                // the rest, as reduce_keys would finish it
//   r.keys();                       // == reduce_keys() of every pushed key
//
// The window holds runs of equal values one time unit apart (a still bone costs one run whatever
// its length: feed times in stream frames). A window above kWindowRuns runs (a bone drifting
// within the bound for a long time) is cut there: the segment ends at its newest key and the next
// one starts from it, which adds a key and keeps the bound. Not thread-safe.
#pragma once

#include "key_reduction.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace axis {

template <class Key> class KeyStreamReducer {
  public:
    // Runs (of equal values) the window may hold before it is cut.
    static constexpr size_t kWindowRuns = 2048;

    void begin(float bound);
    // Times increase. Rotations are put on the hemisphere of the previous key, as reduce_keys does.
    void push(Key key);
    // The keys pushed since the last end_segment() are reduced to the end; the next push() starts a
    // new segment, reduced on its own (its first index in keys() is in segment_starts()).
    void end_segment();

    const std::vector<Key>& keys() const { return out_; }
    // Per segment after the first: the index in keys() of its first key.
    const std::vector<size_t>& segment_starts() const { return segment_starts_; }
    size_t window_runs() const { return runs_.size() - run_begin_; }
    // Times the window was cut (each added a key reduce_keys would not have kept).
    uint64_t window_cuts() const { return cuts_; }
    // Heap bytes held: the kept keys and the window.
    size_t memory_bytes() const;

  private:
    using Value = decltype(Key::value);
    struct Run {
        uint64_t first; // ordinal of its first key in the segment
        float time;     // that key's time; key first + k is at time + k
        Value value;
    };
    static constexpr uint64_t kNone = ~uint64_t(0);

    Key key_at(uint64_t k) const;
    size_t run_of(uint64_t k) const;
    bool segment_ok(uint64_t i, uint64_t j) const;
    // Runs the search as far as the pushed keys decide it; `final`: the segment has no more keys.
    void advance(bool final);
    void restart_at(uint64_t k);

    float bound_ = 0;
    std::vector<Run> runs_;
    size_t run_begin_ = 0;   // runs_ before it lie before the window
    uint64_t count_ = 0;     // keys pushed in this segment
    uint64_t i_ = 0;         // the last kept key
    uint64_t good_ = 0;      // the farthest key a verified segment from i_ reaches
    uint64_t step_ = 1;      // galloping step
    uint64_t bad_ = kNone;   // the nearest key known to fail from i_
    bool bisecting_ = false; // galloping is over for i_
    bool new_segment_ = false;
    uint64_t cuts_ = 0;
    std::vector<Key> out_;
    std::vector<size_t> segment_starts_;
};

extern template class KeyStreamReducer<RotationKey>;
extern template class KeyStreamReducer<PositionKey>;

} // namespace axis
