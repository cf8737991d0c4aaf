// decode_bvh_string (declared in decoder.h).
#include "bvh_string_scanner.h"
#include "decoder.h"

#include <charconv>

namespace axis {

namespace {

bool fail(std::string* error, const char* message) {
    if (error) {
        *error = message;
    }
    return false;
}

} // namespace

bool decode_bvh_string(const uint8_t* data, size_t size, BvhFrame& out, std::string* error) {
    StringScanResult scan = scan_bvh_string(data, size);
    if (scan.status != StringScan::Frame) {
        return fail(error, "not a BVH string frame (\"<index> <name> values ||\")");
    }
    const char* p = reinterpret_cast<const char*>(data);
    const char* end = p + scan.size - 2; // before "||"
    uint32_t index = 0;
    auto [after_index, ec] = std::from_chars(p, end, index);
    if (ec != std::errc()) {
        return fail(error, "BVH string frame avatar index out of range");
    }
    const char* q = after_index;
    while (q < end && is_string_separator(uint8_t(*q))) {
        ++q;
    }
    const char* name = q;
    while (q < end && !is_string_separator(uint8_t(*q))) {
        ++q;
    }
    const std::string_view name_text(name, size_t(q - name));
    int count = 0;
    for (;;) {
        while (q < end && is_string_separator(uint8_t(*q))) {
            ++q;
        }
        if (q >= end) {
            break;
        }
        const char* after = q;
        while (after < end && !is_string_separator(uint8_t(*after))) {
            ++after;
        }
        float v = 0;
        if (!parse_string_value(q, after, v)) {
            return fail(error, "BVH string frame value is not a number");
        }
        out.values[size_t(count++)] = v;
        q = after;
    }
    out.kind = FrameKind::BvhString;
    out.generation = HeaderGeneration::None;
    out.version = Version{};
    out.data_count = uint16_t(count);
    const BvhLayout layout = BvhLayout::from_value_count(count); // string frames carry no flags
    out.with_disp = layout.with_disp;
    out.with_ref = layout.with_ref;
    out.avatar_index = index;
    out.avatar_name.assign(name_text);
    out.frame_index = 0;
    out.raw50 = out.raw54 = out.raw58 = 0;
    out.timecode.reset();
    return true;
}

} // namespace axis
