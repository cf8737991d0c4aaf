#include "capture_file.h"
#include "input_file.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>

#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#include <sys/stat.h>
#else
#include <fcntl.h>
#include <unistd.h>
#endif

namespace axis {

namespace {

void put_u16(uint8_t* p, uint16_t v) {
    p[0] = uint8_t(v);
    p[1] = uint8_t(v >> 8);
}
void put_u32(uint8_t* p, uint32_t v) {
    for (int i = 0; i < 4; ++i) {
        p[i] = uint8_t(v >> (8 * i));
    }
}
void put_u64(uint8_t* p, uint64_t v) {
    for (int i = 0; i < 8; ++i) {
        p[i] = uint8_t(v >> (8 * i));
    }
}
uint16_t get_u16(const uint8_t* p) {
    return uint16_t(p[0] | p[1] << 8);
}
uint32_t get_u32(const uint8_t* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint64_t get_u64(const uint8_t* p) {
    return uint64_t(get_u32(p)) | uint64_t(get_u32(p + 4)) << 32;
}

constexpr size_t kBufferSize = 1 << 16; // CaptureWriter's, allocated once
constexpr uint8_t kChunkMagic[4] = {'C', 'H', 'N', 'K'};
constexpr uint8_t kTypeData = 0, kTypeBoundary = 1;
// Chunk header (version 2) offsets of the two checksums.
constexpr size_t kPayloadCrcAt = 24, kHeaderCrcAt = 28;

constexpr std::array<uint32_t, 256> make_crc_table() {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
        uint32_t c = i;
        for (int k = 0; k < 8; ++k) {
            c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        }
        t[i] = c;
    }
    return t;
}
constexpr std::array<uint32_t, 256> kCrcTable = make_crc_table();

} // namespace

uint32_t capture_crc32(const uint8_t* data, size_t size, uint32_t crc) {
    crc = ~crc;
    for (size_t i = 0; i < size; ++i) {
        crc = kCrcTable[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
    }
    return ~crc;
}

bool is_capture(const uint8_t* data, size_t size) {
    return size >= sizeof kCaptureMagic && std::memcmp(data, kCaptureMagic, sizeof kCaptureMagic) == 0;
}

CaptureWriter::CaptureWriter() = default;
CaptureWriter::~CaptureWriter() {
    close();
}

void CaptureWriter::fail(const char* what) {
    if (!failed_) {
        error_ = std::string(what) + " '" + path_ + "' failed: " + std::strerror(errno);
    }
    failed_ = true;
}

bool CaptureWriter::open(const std::string& path, CaptureTransport transport, std::string* error,
                         CaptureCreate how) {
    close();
    path_ = path;
    error_.clear();
    failed_ = dirty_ = exists_ = false;
    buffered_ = 0;
#ifdef _WIN32
    int flags = _O_WRONLY | _O_CREAT | _O_BINARY | _O_NOINHERIT;
    flags |= how == CaptureCreate::New ? _O_EXCL : _O_TRUNC;
    fd_ = _open(path.c_str(), flags, _S_IREAD | _S_IWRITE);
#else
    int flags = O_WRONLY | O_CREAT | O_CLOEXEC;
    flags |= how == CaptureCreate::New ? O_EXCL : O_TRUNC;
    do {
        fd_ = ::open(path.c_str(), flags, 0666);
    } while (fd_ < 0 && errno == EINTR);
#endif
    if (fd_ < 0) {
        exists_ = how == CaptureCreate::New && errno == EEXIST;
        error_ = (exists_ ? "'" + path + "' exists" : "cannot write '" + path + "': " + std::strerror(errno));
        if (error) {
            *error = error_;
        }
        return false;
    }
    if (!buffer_) {
        buffer_.reset(new uint8_t[kBufferSize]);
        marks_.reset(new Mark[kMaxMarks]);
    }
    written_ = 0;
    mark_head_ = mark_count_ = 0;
    durable_mark_ = 0;
    uint8_t h[kCaptureHeaderSize] = {};
    std::memcpy(h, kCaptureMagic, sizeof kCaptureMagic);
    put_u16(h + 8, kCaptureVersion);
    put_u16(h + 10, uint16_t(kCaptureHeaderSize));
    h[12] = uint8_t(transport);
    int64_t unix_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
    put_u64(h + 16, uint64_t(unix_ns));
    origin_ns_ = -1;
    last_flush_ns_ = 0;
    chunks_ = bytes_ = 0;
    // The header reaches the disk at once, so even an empty capture is a capture.
    if (!put(h, sizeof h) || !flush()) {
        if (error) {
            *error = error_;
        }
        return false;
    }
    return true;
}

// Every byte or a failure: short writes continue, EINTR retries.
bool CaptureWriter::write_out(const uint8_t* data, size_t size) {
    while (size > 0) {
        const unsigned n = unsigned(std::min<size_t>(size, 1u << 30));
#ifdef _WIN32
        const int w = _write(fd_, data, n);
#else
        const ssize_t w = ::write(fd_, data, n);
#endif
        if (w < 0 && errno == EINTR) {
            continue;
        }
        if (w <= 0) {
            if (w == 0) {
                errno = EIO;
            }
            fail("writing");
            return false;
        }
        data += w;
        size -= size_t(w);
        written_ += uint64_t(w);
        retire_marks();
    }
    return true;
}

void CaptureWriter::retire_marks() {
    while (mark_count_ > 0 && marks_[mark_head_].end <= written_) {
        durable_mark_ = marks_[mark_head_].value;
        mark_head_ = (mark_head_ + 1) % kMaxMarks;
        --mark_count_;
    }
}

void CaptureWriter::mark(uint64_t value) {
    if (fd_ < 0 || failed_) {
        return;
    }
    if (buffered_ == 0) { // everything is with the OS already
        durable_mark_ = value;
        return;
    }
    if (mark_count_ == kMaxMarks && !flush()) {
        return;
    }
    marks_[(mark_head_ + mark_count_) % kMaxMarks] = Mark{written_ + buffered_, value};
    ++mark_count_;
}

bool CaptureWriter::put(const uint8_t* data, size_t size) {
    if (buffered_ + size > kBufferSize) {
        if (!write_out(buffer_.get(), buffered_)) {
            return false;
        }
        buffered_ = 0;
    }
    if (size > kBufferSize) {
        if (!write_out(data, size)) {
            return false;
        }
    } else if (size > 0) {
        std::memcpy(buffer_.get() + buffered_, data, size);
        buffered_ += size;
    }
    dirty_ = true;
    return true;
}

bool CaptureWriter::record(uint8_t type, int64_t time_ns, uint32_t ipv4, uint16_t port, const uint8_t* data,
                           uint32_t n) {
    if (origin_ns_ < 0) {
        origin_ns_ = time_ns;
        last_flush_ns_ = time_ns;
    }
    uint8_t h[kCaptureChunkHeaderSize] = {};
    std::memcpy(h, kChunkMagic, 4);
    put_u32(h + 4, n);
    put_u64(h + 8, uint64_t(std::max<int64_t>(0, time_ns - origin_ns_)));
    put_u32(h + 16, ipv4);
    put_u16(h + 20, port);
    h[22] = type;
    put_u32(h + kPayloadCrcAt, capture_crc32(data, n));
    put_u32(h + kHeaderCrcAt, capture_crc32(h, kHeaderCrcAt));
    if (!put(h, sizeof h) || !put(data, n)) {
        return false;
    }
    ++chunks_;
    bytes_ += n;
    return true;
}

bool CaptureWriter::write(int64_t time_ns, uint32_t source_ipv4, uint16_t source_port, const uint8_t* data,
                          size_t size) {
    if (fd_ < 0 || failed_) {
        return false;
    }
    while (size > 0) {
        uint32_t n = size > kCaptureMaxChunk ? kCaptureMaxChunk : uint32_t(size);
        if (!record(kTypeData, time_ns, source_ipv4, source_port, data, n)) {
            return false;
        }
        data += n;
        size -= n;
    }
    return true;
}

bool CaptureWriter::write_boundary(int64_t time_ns) {
    if (fd_ < 0 || failed_) {
        return false;
    }
    return record(kTypeBoundary, time_ns, 0, 0, nullptr, 0);
}

bool CaptureWriter::flush_if_due(int64_t now_ns) {
    if (fd_ < 0 || failed_ || !dirty_ || now_ns - last_flush_ns_ < kCaptureFlushIntervalNs) {
        return !failed_;
    }
    last_flush_ns_ = now_ns;
    return flush();
}

bool CaptureWriter::flush() {
    if (fd_ < 0 || failed_) {
        return !failed_;
    }
    if (buffered_ > 0 && !write_out(buffer_.get(), buffered_)) {
        return false;
    }
    buffered_ = 0;
    dirty_ = false;
    return true;
}

bool CaptureWriter::close(std::string* error) {
    if (fd_ < 0) {
        return !failed_;
    }
    flush();
#ifdef _WIN32
    const int closed = _close(fd_);
#else
    const int closed = ::close(fd_);
#endif
    if (closed != 0 && !(closed < 0 && errno == EINTR)) { // after EINTR the descriptor is gone too
        fail("closing");
    }
    fd_ = -1;
    buffered_ = 0;
    if (failed_ && error) {
        *error = error_;
    }
    return !failed_;
}

CaptureReader::CaptureReader() = default;
CaptureReader::~CaptureReader() {
    close();
}

bool CaptureReader::open(const std::string& path, std::string* error) {
    close();
    // Read as a stream (no size bound), but rewound: a regular file only, never a device.
    std::FILE* f = open_input_file(path, UINT64_MAX, error);
    if (!f) {
        return false;
    }
    return open_stream(f, true, nullptr, 0, path, error);
}

bool CaptureReader::open_stream(std::FILE* file, bool owned, const uint8_t* prefix, size_t prefix_size,
                                const std::string& name, std::string* error) {
    close();
    file_ = file;
    owned_ = owned;
    buf_.resize(std::max<size_t>(prefix_size, 1 << 16));
    if (prefix_size > 0) {
        std::memcpy(buf_.data(), prefix, prefix_size);
    }
    end_ = prefix_size;
    auto fail = [&](const std::string& why) {
        if (error) {
            *error = "'" + name + "': " + why;
        }
        close();
        return false;
    };
    if (!fill(kCaptureHeaderSize) || !is_capture(buf_.data(), end_)) {
        return fail(io_error_ ? std::string("read failed: ") + std::strerror(errno) : "not a capture file");
    }
    const uint8_t* h = buf_.data();
    header_.version = get_u16(h + 8);
    header_size_ = get_u16(h + 10);
    if ((header_.version != 1 && header_.version != 2) || header_size_ < kCaptureHeaderSize) {
        return fail("unsupported capture version " + std::to_string(header_.version));
    }
    chunk_header_size_ = header_.version == 1 ? kCaptureChunkHeaderSizeV1 : kCaptureChunkHeaderSize;
    header_.transport = CaptureTransport(h[12]);
    header_.start_unix_ns = int64_t(get_u64(h + 16));
    // Later versions may grow the header; skip what we do not know.
    if (!fill(header_size_)) {
        return fail("truncated header");
    }
    pos_ = header_size_;
    return true;
}

bool CaptureReader::fill(size_t want) {
    if (end_ - pos_ >= want) {
        return true;
    }
    if (pos_ > 0) {
        std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
        end_ -= pos_;
        pos_ = 0;
    }
    if (buf_.size() < want) {
        buf_.resize(want);
    }
    // Only what is needed: on a pipe, fread() blocks until it has every byte it was asked for.
    while (end_ < want && !eof_ && file_) {
        size_t n = std::fread(buf_.data() + end_, 1, want - end_, file_);
        end_ += n;
        if (n == 0) {
            eof_ = true;
            io_error_ = std::ferror(file_) != 0;
        }
    }
    return end_ >= want;
}

bool CaptureReader::header_ok(const uint8_t* h) const {
    if (std::memcmp(h, kChunkMagic, 4) != 0 || get_u32(h + 4) > kCaptureMaxChunk) {
        return false;
    }
    if (header_.version == 1) {
        return true;
    }
    return get_u32(h + kHeaderCrcAt) == capture_crc32(h, kHeaderCrcAt) &&
           (h[22] == kTypeData || (h[22] == kTypeBoundary && get_u32(h + 4) == 0));
}

void CaptureReader::mark_damage(uint64_t bytes) {
    if (!in_damage_) {
        ++damage_.chunks;
        in_damage_ = true;
    }
    damage_.bytes_skipped += bytes;
}

// Skips to the next chunk magic after pos_ (the caller checks the header there). False at the end.
bool CaptureReader::resync() {
    size_t from = pos_ + 1;
    for (;;) {
        const uint8_t* end = buf_.data() + end_;
        const uint8_t* hit = from < end_ ? std::search(static_cast<const uint8_t*>(buf_.data() + from), end,
                                                       kChunkMagic, kChunkMagic + 4)
                                         : end;
        if (hit != end) {
            mark_damage(uint64_t(hit - (buf_.data() + pos_)));
            pos_ = size_t(hit - buf_.data());
            return true;
        }
        // Keep the last 3 bytes: they may be the start of a magic split across reads.
        const size_t keep_from = std::max(from, end_ >= 3 ? end_ - 3 : 0);
        mark_damage(keep_from - pos_);
        pos_ = keep_from;
        const size_t keep = end_ - pos_;
        fill(keep + 4096);
        from = pos_;
        if (end_ - pos_ <= keep) {
            mark_damage(end_ - pos_);
            pos_ = end_;
            return false;
        }
    }
}

bool CaptureReader::next(CaptureChunk& chunk, std::string* error) {
    if (!file_) {
        return false;
    }
    for (;;) {
        if (!fill(chunk_header_size_)) {
            if (end_ > pos_) {
                damage_.truncated = true;
                mark_damage(end_ - pos_);
                pos_ = end_;
            }
            break;
        }
        const uint8_t* h = buf_.data() + pos_;
        if (!header_ok(h)) {
            if (!resync()) {
                break;
            }
            continue;
        }
        const uint32_t n = get_u32(h + 4);
        if (!fill(chunk_header_size_ + n)) {
            damage_.truncated = true;
            mark_damage(end_ - pos_);
            pos_ = end_;
            break;
        }
        h = buf_.data() + pos_;
        const uint8_t* payload = h + chunk_header_size_;
        if (header_.version >= 2 && get_u32(h + kPayloadCrcAt) != capture_crc32(payload, n)) {
            // The header is sound, so its size is: only this chunk is lost.
            mark_damage(chunk_header_size_ + n);
            pos_ += chunk_header_size_ + n;
            in_damage_ = false;
            continue;
        }
        in_damage_ = false;
        pos_ += chunk_header_size_ + n;
        chunk.boundary = header_.version >= 2 && h[22] == kTypeBoundary;
        if (chunk.boundary && !report_boundaries_) {
            continue;
        }
        chunk.time_ns = int64_t(std::min<uint64_t>(get_u64(h + 8), uint64_t(kCaptureMaxTimeNs)));
        chunk.source_ipv4 = get_u32(h + 16);
        chunk.source_port = get_u16(h + 20);
        chunk.bytes.assign(payload, payload + n);
        return true;
    }
    if (io_error_ && error) {
        *error = std::string("read failed: ") + std::strerror(errno);
    }
    return false;
}

bool CaptureReader::rewind() {
    if (!file_ || std::fseek(file_, long(header_size_), SEEK_SET) != 0) {
        return false;
    }
    pos_ = end_ = 0;
    eof_ = io_error_ = in_damage_ = false;
    return true;
}

void CaptureReader::close() {
    if (file_ && owned_) {
        std::fclose(file_);
    }
    file_ = nullptr;
    owned_ = false;
    pos_ = end_ = 0;
    eof_ = io_error_ = in_damage_ = false;
    damage_ = CaptureDamage{};
    header_ = CaptureHeader{};
}
} // namespace axis
