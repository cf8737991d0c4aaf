// Capture files: the raw stream exactly as it came off the socket, chunk by chunk, each chunk
// with its receive time and sender, so a replay goes through the same framer with the same
// chunking and timing. Format (version 2; version 1 still reads) in docs/capture_format.md.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace axis {

constexpr char kCaptureMagic[8] = {'A', 'X', 'M', 'O', 'C', 'A', 'P', '\0'};
constexpr uint16_t kCaptureVersion = 2;
constexpr size_t kCaptureHeaderSize = 32;
constexpr size_t kCaptureChunkHeaderSizeV1 = 24;
constexpr size_t kCaptureChunkHeaderSize = 32;
constexpr uint32_t kCaptureMaxChunk = 1u << 20;
// Readers clamp chunk times to this (about 36 years), so sums of a few of them cannot overflow.
constexpr int64_t kCaptureMaxTimeNs = int64_t(1) << 60;
// A writer flushes its buffer when this much time passed since the last flush.
constexpr int64_t kCaptureFlushIntervalNs = 500'000'000;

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
    // A connection boundary: the receiver reset its framers here (a TCP reconnect), so a
    // reader resets every framer too. No bytes.
    bool boundary = false;
    std::vector<uint8_t> bytes;
};

// What a reader skipped because it was damaged.
struct CaptureDamage {
    uint64_t chunks = 0;        // damaged stretches (a bad checksum, a bad header, a cut-off tail)
    uint64_t bytes_skipped = 0; // bytes of them, headers included
    bool truncated = false;     // the file ends inside a chunk
    bool any() const { return chunks > 0; }
};

// True when `data` starts with the capture magic (e.g. to tell a capture from a raw dump).
bool is_capture(const uint8_t* data, size_t size);

// CRC-32 (IEEE 802.3, as zlib's crc32), continued from `crc`.
uint32_t capture_crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

// How CaptureWriter::open treats a path that exists.
enum class CaptureCreate : uint8_t {
    Replace, // truncate it (a FIFO or a device is opened as it is)
    New,     // fail, with exists() true: the file is created only if no file of that name exists,
             // atomically (O_EXCL), so nothing is ever overwritten and a FIFO is never opened
};

// Writes through a plain file descriptor and its own buffer, not stdio: a writer left blocked in
// a write (a FIFO nobody reads, a hung share) then cannot hang the process's exit, which flushes
// every stdio stream.
class CaptureWriter {
  public:
    CaptureWriter();
    ~CaptureWriter();
    CaptureWriter(const CaptureWriter&) = delete;
    CaptureWriter& operator=(const CaptureWriter&) = delete;
    bool open(const std::string& path, CaptureTransport transport, std::string* error = nullptr,
              CaptureCreate how = CaptureCreate::Replace);
    bool is_open() const { return fd_ >= 0; }
    // The last open() with CaptureCreate::New failed because the path exists.
    bool exists() const { return exists_; }
    // time_ns is any steady clock; the file stores it relative to the first chunk.
    // Never allocates (the file buffer is allocated in open()). False once anything failed.
    bool write(int64_t time_ns, uint32_t source_ipv4, uint16_t source_port, const uint8_t* data, size_t size);
    // A connection-boundary record (see CaptureChunk::boundary).
    bool write_boundary(int64_t time_ns);
    // Pushes buffered chunks to the OS when kCaptureFlushIntervalNs passed since the last flush.
    bool flush_if_due(int64_t now_ns);
    bool flush();
    bool close(std::string* error = nullptr);
    // True after a write, flush or close failed; error() says why ("No space left on device").
    bool failed() const { return failed_; }
    const std::string& error() const { return error_; }
    uint64_t chunks() const { return chunks_; }
    uint64_t bytes() const { return bytes_; }
    // Ties `value` (say, the frames complete so far) to everything written up to now. durable_mark()
    // is the last value all of whose bytes reached the OS: buffered bytes that a failing flush (a full
    // disk) never wrote do not count. Never allocates; a full set of pending marks flushes first.
    void mark(uint64_t value);
    uint64_t durable_mark() const { return durable_mark_; }

  private:
    static constexpr size_t kMaxMarks = 1024;
    struct Mark {
        uint64_t end = 0; // file offset just past the marked bytes
        uint64_t value = 0;
    };
    void retire_marks();

    bool put(const uint8_t* data, size_t size);
    bool write_out(const uint8_t* data, size_t size);
    bool record(uint8_t type, int64_t time_ns, uint32_t ipv4, uint16_t port, const uint8_t* data, uint32_t n);
    void fail(const char* what);

    int fd_ = -1;
    std::unique_ptr<uint8_t[]> buffer_;
    size_t buffered_ = 0;
    std::string path_, error_;
    int64_t origin_ns_ = -1, last_flush_ns_ = 0;
    uint64_t chunks_ = 0, bytes_ = 0;
    uint64_t written_ = 0; // bytes the OS accepted
    std::unique_ptr<Mark[]> marks_;
    size_t mark_head_ = 0, mark_count_ = 0;
    uint64_t durable_mark_ = 0;
    bool failed_ = false, dirty_ = false, exists_ = false;
};

// Reads version 1 and 2 captures from files, pipes or stdin. A damaged chunk is skipped and
// counted in damage(): version 2 checks every chunk's checksums and resyncs on the next valid
// chunk header, so damage costs at most the damaged chunk; version 1 resyncs on the chunk magic.
class CaptureReader {
  public:
    CaptureReader();
    ~CaptureReader();
    CaptureReader(const CaptureReader&) = delete;
    CaptureReader& operator=(const CaptureReader&) = delete;
    bool open(const std::string& path, std::string* error = nullptr);
    // Reads from `file` whose first `prefix_size` bytes were already consumed (into `prefix`,
    // e.g. to sniff the format), so nothing is lost on a pipe. Closes `file` only when `owned`.
    bool open_stream(std::FILE* file, bool owned, const uint8_t* prefix, size_t prefix_size,
                     const std::string& name, std::string* error = nullptr);
    const CaptureHeader& header() const { return header_; }
    // When false (the default), next() skips connection-boundary records.
    void set_report_boundaries(bool report) { report_boundaries_ = report; }
    // False at the end, or (with a message) when reading failed. Damage is not an error: it is
    // skipped and counted.
    bool next(CaptureChunk& chunk, std::string* error = nullptr);
    const CaptureDamage& damage() const { return damage_; }
    bool read_failed() const { return io_error_; }
    // Back to the first chunk (files only, not pipes).
    bool rewind();
    void close();

  private:
    bool fill(size_t want);
    bool header_ok(const uint8_t* h) const;
    bool resync();
    void mark_damage(uint64_t bytes);

    std::FILE* file_ = nullptr;
    bool owned_ = false;
    CaptureHeader header_;
    size_t header_size_ = kCaptureHeaderSize, chunk_header_size_ = kCaptureChunkHeaderSize;
    std::vector<uint8_t> buf_;
    size_t pos_ = 0, end_ = 0;
    bool eof_ = false, io_error_ = false, in_damage_ = false, report_boundaries_ = false;
    CaptureDamage damage_;
};

} // namespace axis
