// Things the main thread needs to hear about, drained with Receiver::poll_event(). Fixed size
// so the network thread can queue them without allocating.
#pragma once

#include "core/protocol/avatar_name.h"

#include <cstdint>
#include <string_view>

namespace axis {

enum class ReceiverEventType : uint8_t {
    Connected,    // TCP connected / UDP socket bound / simulator started
    Disconnected, // TCP connection lost or closed (a reconnect follows)
    AvatarAdded,  // first frame of an avatar (or first after it was lost)
    AvatarLost,   // no frame for stale_timeout
    Error,        // text in message (connect failures, decode errors, queue overflow, ...)
};

std::string_view to_string(ReceiverEventType type);

struct ReceiverEvent {
    // Room for the longest message the core writes: a played capture's end with every kind of
    // loss (damage_summary, core/sim/capture_source.h) is about 180 characters.
    static constexpr size_t kMessageCapacity = 256;

    ReceiverEventType type = ReceiverEventType::Error;
    uint32_t avatar_index = 0;           // AvatarAdded / AvatarLost
    AvatarName avatar_name;              // AvatarAdded / AvatarLost
    int64_t time_ns = 0;                 // monotonic_ns()
    char message[kMessageCapacity] = {}; // NUL-terminated, truncated

    void set_message(std::string_view text);
    std::string_view message_view() const;
};

} // namespace axis
