#include "remote_scan.h"

#include "byte_io.h"

namespace axis {

RemoteScanResult scan_remote_message(const uint8_t* p, size_t n) {
    if (n < kRemoteHeaderSize) {
        // Reject early what cannot become a message, so garbage is not held back.
        if (n >= 2 && wire::u16(p) != kRemoteToken1) {
            return {RemoteScan::Invalid, 0};
        }
        if (n >= 4 && wire::u16(p + 2) != kRemoteType) {
            return {RemoteScan::Invalid, 0};
        }
        return {RemoteScan::NeedMore, 0};
    }
    if (wire::u16(p) != kRemoteToken1 || wire::u16(p + 2) != kRemoteType) {
        return {RemoteScan::Invalid, 0};
    }
    const uint32_t json_size = wire::u32(p + 4);
    if (json_size == 0 || json_size > kMaxRemoteJsonBytes) {
        return {RemoteScan::Invalid, 0};
    }
    const size_t size = kRemoteHeaderSize + json_size + kRemoteTrailerSize;
    if (n < size) {
        return {RemoteScan::NeedMore, 0};
    }
    if (wire::u16(p + size - 2) != kRemoteToken2) {
        return {RemoteScan::Invalid, 0};
    }
    return {RemoteScan::Message, size};
}

std::string_view remote_message_json(const uint8_t* message, size_t size) {
    return {reinterpret_cast<const char*>(message + kRemoteHeaderSize),
            size - kRemoteHeaderSize - kRemoteTrailerSize};
}

} // namespace axis
