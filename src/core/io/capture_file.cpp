#include "capture_file.h"

#include <cerrno>
#include <chrono>
#include <cstring>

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

constexpr uint8_t kChunkMagic[4] = {'C', 'H', 'N', 'K'};

} // namespace

bool is_capture(const uint8_t* data, size_t size) {
    return size >= sizeof kCaptureMagic && std::memcmp(data, kCaptureMagic, sizeof kCaptureMagic) == 0;
}

CaptureWriter::CaptureWriter() = default;
CaptureWriter::~CaptureWriter() {
    close();
}

bool CaptureWriter::open(const std::string& path, CaptureTransport transport, std::string* error) {
    close();
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_) {
        if (error) {
            *error = "cannot write '" + path + "': " + std::strerror(errno);
        }
        return false;
    }
    buffer_.reset(new char[1 << 16]);
    std::setvbuf(file_, buffer_.get(), _IOFBF, 1 << 16);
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
    chunks_ = bytes_ = 0;
    failed_ = std::fwrite(h, 1, sizeof h, file_) != sizeof h;
    return !failed_;
}

bool CaptureWriter::write(int64_t time_ns, uint32_t source_ipv4, uint16_t source_port, const uint8_t* data,
                          size_t size) {
    if (!file_ || failed_) {
        return false;
    }
    if (origin_ns_ < 0) {
        origin_ns_ = time_ns;
    }
    while (size > 0) {
        uint32_t n = size > kCaptureMaxChunk ? kCaptureMaxChunk : uint32_t(size);
        uint8_t h[kCaptureChunkHeaderSize] = {};
        std::memcpy(h, kChunkMagic, 4);
        put_u32(h + 4, n);
        put_u64(h + 8, uint64_t(time_ns - origin_ns_));
        put_u32(h + 16, source_ipv4);
        put_u16(h + 20, source_port);
        if (std::fwrite(h, 1, sizeof h, file_) != sizeof h || std::fwrite(data, 1, n, file_) != n) {
            failed_ = true;
            return false;
        }
        ++chunks_;
        bytes_ += n;
        data += n;
        size -= n;
    }
    return true;
}

bool CaptureWriter::close(std::string* error) {
    if (!file_) {
        return true;
    }
    bool ok = !failed_;
    ok = std::fclose(file_) == 0 && ok;
    file_ = nullptr;
    if (!ok && error) {
        *error = "writing the capture failed";
    }
    return ok;
}

CaptureReader::CaptureReader() = default;
CaptureReader::~CaptureReader() {
    close();
}

bool CaptureReader::open(const std::string& path, std::string* error) {
    close();
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) {
        if (error) {
            *error = "cannot read '" + path + "': " + std::strerror(errno);
        }
        return false;
    }
    uint8_t h[kCaptureHeaderSize];
    if (std::fread(h, 1, sizeof h, file_) != sizeof h || !is_capture(h, sizeof h)) {
        if (error) {
            *error = "'" + path + "' is not a capture file";
        }
        close();
        return false;
    }
    header_.version = get_u16(h + 8);
    uint16_t header_size = get_u16(h + 10);
    if (header_.version != kCaptureVersion || header_size < kCaptureHeaderSize) {
        if (error) {
            *error = "'" + path + "': unsupported capture version " + std::to_string(header_.version);
        }
        close();
        return false;
    }
    header_.transport = CaptureTransport(h[12]);
    header_.start_unix_ns = int64_t(get_u64(h + 16));
    // Newer minor additions may extend the header; skip what we do not know.
    if (header_size > kCaptureHeaderSize) {
        std::fseek(file_, long(header_size), SEEK_SET);
    }
    return true;
}

bool CaptureReader::next(CaptureChunk& chunk, std::string* error) {
    if (!file_) {
        return false;
    }
    uint8_t h[kCaptureChunkHeaderSize];
    size_t got = std::fread(h, 1, sizeof h, file_);
    if (got == 0) {
        return false;
    }
    if (got != sizeof h || std::memcmp(h, kChunkMagic, 4) != 0) {
        if (error) {
            *error = "damaged chunk header";
        }
        return false;
    }
    uint32_t n = get_u32(h + 4);
    if (n > kCaptureMaxChunk) {
        if (error) {
            *error = "chunk too large";
        }
        return false;
    }
    chunk.time_ns = int64_t(get_u64(h + 8));
    chunk.source_ipv4 = get_u32(h + 16);
    chunk.source_port = get_u16(h + 20);
    chunk.bytes.resize(n);
    if (std::fread(chunk.bytes.data(), 1, n, file_) != n) {
        if (error) {
            *error = "truncated chunk";
        }
        return false;
    }
    return true;
}

bool CaptureReader::rewind() {
    if (!file_) {
        return false;
    }
    return std::fseek(file_, long(kCaptureHeaderSize), SEEK_SET) == 0;
}

void CaptureReader::close() {
    if (file_) {
        std::fclose(file_);
        file_ = nullptr;
    }
}

} // namespace axis
