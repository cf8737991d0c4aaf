// Remote-control messages for tests that play Axis Studio's client side without a socket: a
// command as the SDK writes it, and the replies read back out of stream bytes.
#pragma once

#include "core/remote/remote_command.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace axis::test {

// The JSON text of a command; `extra` is appended inside the object (",\"Key\":value").
std::string command(std::string_view name, uint32_t index, const std::string& extra = "");
// Every 0xD4DF message in `bytes`, parsed (a message that does not parse fails the test).
std::vector<RemoteReply> parse_replies(const std::vector<uint8_t>& bytes);

} // namespace axis::test
