#include "key_stream_reducer.h"

#include <algorithm>
#include <cstring>
#include <glm/geometric.hpp>

namespace axis {

namespace {

// reduce_keys() keeps consecutive rotations on one hemisphere; positions need nothing.
void orient(RotationKey& key, const glm::quat& previous) {
    if (glm::dot(previous, key.value) < 0) {
        key.value = -key.value;
    }
}
void orient(PositionKey&, const glm::vec3&) {}

template <class Value> bool same_bits(const Value& a, const Value& b) {
    return std::memcmp(&a, &b, sizeof(Value)) == 0;
}

// Whether a segment whose ends both hold a key's exact value is within `bound` at that key without
// computing it: a position lerp of equal ends is that value exactly; a rotation slerp of equal
// ends is it within a few float ulps (about 1e-4 degree), far under any bound of 1e-3 degree or
// more. Below that, every key is computed, as reduce_keys does.
bool still_within(const RotationKey&, float bound) {
    return bound >= 1e-3f;
}
bool still_within(const PositionKey&, float) {
    return true;
}

} // namespace

template <class Key> void KeyStreamReducer<Key>::begin(float bound) {
    *this = KeyStreamReducer{};
    bound_ = bound;
}

template <class Key> size_t KeyStreamReducer<Key>::run_of(uint64_t k) const {
    auto it = std::upper_bound(runs_.begin() + long(run_begin_), runs_.end(), k,
                               [](uint64_t v, const Run& r) { return v < r.first; });
    return size_t(it - runs_.begin()) - 1;
}

template <class Key> Key KeyStreamReducer<Key>::key_at(uint64_t k) const {
    const Run& r = runs_[run_of(k)];
    return Key{r.time + float(k - r.first), r.value};
}

template <class Key> bool KeyStreamReducer<Key>::segment_ok(uint64_t i, uint64_t j) const {
    const Key a = key_at(i);
    const Key b = key_at(j);
    const bool ends_equal = same_bits(a.value, b.value) && still_within(a, bound_);
    for (size_t r = run_of(i + 1); r < runs_.size(); ++r) {
        const Run& run = runs_[r];
        const uint64_t end = r + 1 < runs_.size() ? runs_[r + 1].first : count_; // exclusive
        const uint64_t lo = std::max(run.first, i + 1);
        const uint64_t hi = std::min(end, j); // exclusive
        if (lo >= j) {
            break;
        }
        if (ends_equal && same_bits(run.value, a.value)) {
            continue;
        }
        for (uint64_t m = lo; m < hi; ++m) {
            if (interpolation_error(a, b, Key{run.time + float(m - run.first), run.value}) > bound_) {
                return false;
            }
        }
    }
    return true;
}

template <class Key> void KeyStreamReducer<Key>::restart_at(uint64_t k) {
    i_ = k;
    good_ = k + 1;
    step_ = 1;
    bad_ = kNone;
    bisecting_ = false;
    run_begin_ = run_of(k);
    // Drop the runs behind the window now and then (amortised O(1) per run).
    if (run_begin_ > 256 && run_begin_ * 2 > runs_.size()) {
        runs_.erase(runs_.begin(), runs_.begin() + long(run_begin_));
        run_begin_ = 0;
    }
}

template <class Key> void KeyStreamReducer<Key>::advance(bool final) {
    // reduce_keys' loop, resumable: a probe runs once its keys have arrived, and the clamp to the
    // last key (which decides where galloping stops) only once the segment is known to end.
    while (i_ + 1 < count_) {
        if (!bisecting_) {
            uint64_t cand = i_ + 1 + step_;
            if (!final && cand + 1 >= count_) {
                return; // cand might be the last key: wait for one more, or for the end
            }
            if (cand >= count_) {
                cand = count_ - 1;
            }
            if (cand <= good_) {
                bisecting_ = true;
            } else if (segment_ok(i_, cand)) {
                good_ = cand;
                if (cand == count_ - 1) {
                    bisecting_ = true;
                } else {
                    step_ *= 2;
                }
            } else {
                bad_ = cand;
                bisecting_ = true;
            }
            continue;
        }
        if (bad_ != kNone && bad_ - good_ > 1) {
            const uint64_t mid = good_ + (bad_ - good_) / 2;
            if (segment_ok(i_, mid)) {
                good_ = mid;
            } else {
                bad_ = mid;
            }
            continue;
        }
        out_.push_back(key_at(good_));
        restart_at(good_);
    }
}

template <class Key> void KeyStreamReducer<Key>::push(Key key) {
    if (new_segment_) {
        segment_starts_.push_back(out_.size());
        new_segment_ = false;
    }
    if (count_ > 0) {
        orient(key, runs_.empty() ? out_.back().value : runs_.back().value);
    }
    if (!(bound_ > 0)) {
        out_.push_back(key);                               // reduce_keys keeps every key
        runs_.assign(1, Run{count_, key.time, key.value}); // the previous value, for orient()
        ++count_;
        return;
    }
    const bool extends = count_ > 0 && same_bits(runs_.back().value, key.value) &&
                         runs_.back().time + float(count_ - runs_.back().first) == key.time;
    if (!extends) {
        runs_.push_back(Run{count_, key.time, key.value});
    }
    ++count_;
    if (count_ == 1) {
        out_.push_back(key);
        restart_at(0);
        return;
    }
    advance(false);
    if (window_runs() > kWindowRuns) {
        advance(true); // the segment ends at the newest key, which the next search starts from
        ++cuts_;
    }
}

template <class Key> void KeyStreamReducer<Key>::end_segment() {
    if (bound_ > 0) {
        advance(true);
    }
    runs_.clear();
    run_begin_ = 0;
    count_ = 0;
    new_segment_ = true;
}

template <class Key> size_t KeyStreamReducer<Key>::memory_bytes() const {
    return out_.capacity() * sizeof(Key) + runs_.capacity() * sizeof(Run) +
           segment_starts_.capacity() * sizeof(size_t);
}

template class KeyStreamReducer<RotationKey>;
template class KeyStreamReducer<PositionKey>;

} // namespace axis
