// How long the lossless path (the receiver's record queue, the feed's taps) keeps frames that
// nobody has read yet: a reader that stalls (a shader compile, an import, a garbage-heavy script
// on the main thread) for less than this loses nothing, whatever the stream's rate and number of
// performers. The buffers grow to hold that span of the stream as it is measured, so memory
// follows the stream and the longest stall; past the span the oldest frames go, counted. The one
// home of that bound.
#pragma once

#include <cstdint>

namespace axis {

constexpr double kRecordWindowSeconds = 5.0;

// Whether a buffer holding a frame received at `oldest_ns` must let it go to make room for one
// received at `newest_ns` (both on the receiver's steady clock).
constexpr bool beyond_record_window(int64_t oldest_ns, int64_t newest_ns) {
    return double(newest_ns - oldest_ns) > kRecordWindowSeconds * 1e9;
}

} // namespace axis
