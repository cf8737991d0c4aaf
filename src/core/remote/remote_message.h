// Framing of the remote-control channel (protocol.md §14): 0xD4DF, 0x004A, u32 N, N bytes of
// JSON, 0xE4DF. The same bytes in both directions. Independent of the frame framer: the framer
// calls scan_remote_message() when it meets 0xD4DF, and RemoteMessageReader does the same job
// on a stream that carries only these messages (the simulator's side of a connection).
#pragma once

#include "core/protocol/frame_kind.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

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
// Appends one framed message carrying `json`. False (nothing appended) when json is too long.
bool encode_remote_message(std::string_view json, std::vector<uint8_t>& out);

struct RemoteReaderStats {
    uint64_t messages = 0;
    uint64_t bytes_skipped = 0; // garbage between messages
    uint64_t resyncs = 0;
};

// Incremental reader for a stream of messages only: feed chunks of any size, take whole JSON
// texts out. Holds at most one message's bytes; garbage is skipped and counted.
class RemoteMessageReader {
  public:
    void feed(const uint8_t* data, size_t size);
    // The next message's JSON text (valid until the next feed/next call).
    bool next(std::string_view& json);
    void reset();
    const RemoteReaderStats& stats() const { return stats_; }

  private:
    void skip(size_t n);
    std::vector<uint8_t> buf_;
    size_t begin_ = 0;
    bool resyncing_ = false;
    RemoteReaderStats stats_;
};

} // namespace axis
