// Framing of the remote-control channel (protocol.md §14): 0xD4DF, 0x004A, u32 N, N bytes of
// JSON, 0xE4DF. The same bytes in both directions. The scan of one message is in
// core/protocol/remote_scan.h: the frame framer calls it when it meets 0xD4DF, and
// RemoteMessageReader does the same job on a stream that carries only these messages (the
// simulator's side of a connection).
#pragma once

#include "core/protocol/remote_scan.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace axis {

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
