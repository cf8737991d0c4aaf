// The steady clock of the whole core, in nanoseconds: frames are stamped with it on the network
// thread (FrameInfo::receive_ns), and timeouts, rates and latencies are measured on it. One
// clock, so a time taken on one thread compares with a time taken on any other.
#pragma once

#include <cstdint>

namespace axis {

int64_t monotonic_ns();

} // namespace axis
