#include "receiver_event.h"

#include <algorithm>
#include <cstring>

namespace axis {

std::string_view to_string(ReceiverEventType type) {
    switch (type) {
    case ReceiverEventType::Connected:
        return "connected";
    case ReceiverEventType::Disconnected:
        return "disconnected";
    case ReceiverEventType::AvatarAdded:
        return "avatar_added";
    case ReceiverEventType::AvatarLost:
        return "avatar_lost";
    case ReceiverEventType::Error:
        return "error";
    }
    return "unknown";
}

void ReceiverEvent::set_message(std::string_view text) {
    size_t n = std::min(text.size(), kMessageCapacity - 1);
    std::memcpy(message, text.data(), n);
    message[n] = '\0';
}

std::string_view ReceiverEvent::message_view() const {
    return {message, std::strlen(message)};
}

} // namespace axis
