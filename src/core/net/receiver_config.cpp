#include "core/net/receiver_config.h"

#include <algorithm>

namespace axis {

void clamp_to_limits(ReceiverConfig& config) {
    config.max_avatars = std::clamp(config.max_avatars, 1, kMaxAvatars);
    config.stale_timeout_ms = std::clamp(config.stale_timeout_ms, kMinStaleTimeoutMs, kMaxStaleTimeoutMs);
    config.reconnect_max_ms = std::clamp(config.reconnect_max_ms, kMinReconnectMs, kMaxReconnectMs);
    config.reconnect_min_ms = std::clamp(config.reconnect_min_ms, 1, config.reconnect_max_ms);
    config.command_timeout_ms =
        std::clamp(config.command_timeout_ms, kMinCommandTimeoutMs, kMaxCommandTimeoutMs);
    // Room the queues start with (they are allocated at start): at least one frame, and eight events.
    config.record_queue_capacity = std::max(1, config.record_queue_capacity);
    config.event_queue_capacity = std::max(8, config.event_queue_capacity);
}

} // namespace axis
