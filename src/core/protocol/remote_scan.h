// The wire shape of a remote-control message (protocol.md §14): 0xD4DF, 0x004A, u32 N, N bytes
// of JSON, 0xE4DF, the same bytes in both directions. Here, below the framer, because the framer
// meets these messages interleaved with frames on one connection and must know where each ends;
// what the JSON says is core/remote's (remote_message.h, remote_command.h).
#pragma once

#include "core/protocol/frame_kind.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace axis {

// kRemoteToken1, kRemoteType (constant 0x004A: the only value the SDK writes or accepts) and
// kRemoteToken2 are in core/protocol/frame_kind.h with the other tokens.
constexpr size_t kRemoteHeaderSize = 8;
constexpr size_t kRemoteTrailerSize = 2;
// Noitom's SDK has no bound on N, so one huge N wedges its stream. Real messages are a few
// hundred bytes; anything announcing more than this is garbage and is resynchronised past.
constexpr size_t kMaxRemoteJsonBytes = 16384;

enum class RemoteScan : uint8_t { Message, NeedMore, Invalid };

struct RemoteScanResult {
    RemoteScan status;
    size_t size; // whole message bytes (Message)
};

// Looks at bytes that start with 0xD4DF: a whole message, not enough bytes yet, or not a
// message (wrong subtype, N above the cap, trailer missing). Reads at most n bytes.
RemoteScanResult scan_remote_message(const uint8_t* p, size_t n);
// The JSON text of a whole message that scan_remote_message() accepted.
std::string_view remote_message_json(const uint8_t* message, size_t size);

} // namespace axis
