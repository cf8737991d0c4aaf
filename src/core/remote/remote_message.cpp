#include "remote_message.h"

#include "core/protocol/byte_io.h"

#include <algorithm>

namespace axis {

bool encode_remote_message(std::string_view json, std::vector<uint8_t>& out) {
    if (json.empty() || json.size() > kMaxRemoteJsonBytes) {
        return false;
    }
    uint8_t header[kRemoteHeaderSize];
    wire::put_u16(header, kRemoteToken1);
    wire::put_u16(header + 2, kRemoteType);
    wire::put_u32(header + 4, uint32_t(json.size()));
    out.insert(out.end(), header, header + kRemoteHeaderSize);
    out.insert(out.end(), json.begin(), json.end());
    uint8_t trailer[2];
    wire::put_u16(trailer, kRemoteToken2);
    out.insert(out.end(), trailer, trailer + 2);
    return true;
}

void RemoteMessageReader::reset() {
    buf_.clear();
    begin_ = 0;
    resyncing_ = false;
}

void RemoteMessageReader::feed(const uint8_t* data, size_t size) {
    if (begin_ > 0) {
        buf_.erase(buf_.begin(), buf_.begin() + long(begin_));
        begin_ = 0;
    }
    buf_.insert(buf_.end(), data, data + size);
}

void RemoteMessageReader::skip(size_t n) {
    if (!resyncing_) {
        resyncing_ = true;
        ++stats_.resyncs;
    }
    stats_.bytes_skipped += n;
    begin_ += n;
}

bool RemoteMessageReader::next(std::string_view& json) {
    while (begin_ < buf_.size()) {
        const uint8_t* p = buf_.data() + begin_;
        const size_t n = buf_.size() - begin_;
        if (p[0] != 0xDF) {
            const uint8_t* hit = std::find(p + 1, p + n, uint8_t(0xDF));
            skip(size_t(hit - p));
            continue;
        }
        RemoteScanResult r = scan_remote_message(p, n);
        if (r.status == RemoteScan::NeedMore) {
            return false; // at most header + kMaxRemoteJsonBytes + trailer are held
        }
        if (r.status == RemoteScan::Invalid) {
            skip(1);
            continue;
        }
        json = remote_message_json(p, r.size);
        begin_ += r.size;
        resyncing_ = false;
        ++stats_.messages;
        return true;
    }
    return false;
}

} // namespace axis
