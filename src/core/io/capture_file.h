// Capture files: the raw stream exactly as it came off the socket, chunk by chunk, each chunk
// with its receive time and sender, so a replay goes through the same framer with the same
// chunking and timing. Format (version 1) in docs/capture_format.md.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace axis {

constexpr char kCaptureMagic[8] = {'A', 'X', 'M', 'O', 'C', 'A', 'P', '\0'};
constexpr uint16_t kCaptureVersion = 1;
constexpr size_t kCaptureHeaderSize = 32;
constexpr size_t kCaptureChunkHeaderSize = 24;
constexpr uint32_t kCaptureMaxChunk = 1u << 20;

enum class CaptureTransport : uint8_t { Tcp = 0, Udp = 1, Simulated = 2, Unknown = 255 };

struct CaptureHeader {
    uint16_t version = kCaptureVersion;
    CaptureTransport transport = CaptureTransport::Unknown;
    int64_t start_unix_ns = 0; // wall clock at the start, for humans
};

struct CaptureChunk {
    int64_t time_ns = 0;      // receive time, nanoseconds since the capture started
    uint32_t source_ipv4 = 0; // UDP sender (0 for a TCP stream)
    uint16_t source_port = 0;
    std::vector<uint8_t> bytes;
};

// True when `data` starts with the capture magic (e.g. to tell a capture from a raw dump).
bool is_capture(const uint8_t* data, size_t size);

class CaptureWriter {
  public:
    CaptureWriter();
    ~CaptureWriter();
    bool open(const std::string& path, CaptureTransport transport, std::string* error = nullptr);
    bool is_open() const { return file_ != nullptr; }
    // time_ns is any steady clock; the file stores it relative to the first chunk.
    // Never allocates (the file buffer is allocated in open()).
    bool write(int64_t time_ns, uint32_t source_ipv4, uint16_t source_port, const uint8_t* data, size_t size);
    bool close(std::string* error = nullptr);
    uint64_t chunks() const { return chunks_; }
    uint64_t bytes() const { return bytes_; }

  private:
    std::FILE* file_ = nullptr;
    std::unique_ptr<char[]> buffer_;
    int64_t origin_ns_ = -1;
    uint64_t chunks_ = 0, bytes_ = 0;
    bool failed_ = false;
};

class CaptureReader {
  public:
    CaptureReader();
    ~CaptureReader();
    bool open(const std::string& path, std::string* error = nullptr);
    const CaptureHeader& header() const { return header_; }
    // False at the end, or (with a message) on a damaged chunk.
    bool next(CaptureChunk& chunk, std::string* error = nullptr);
    // Back to the first chunk.
    bool rewind();
    void close();

  private:
    std::FILE* file_ = nullptr;
    CaptureHeader header_;
};

} // namespace axis
