#include "encoder.h"

#include "byte_io.h"
#include "calc_fields.h"

#include <cstdio>

namespace axis {

namespace {

// The header fields both Calc kinds have at the same offsets (docs/protocol.md §4.1, §4.2).
template <typename Frame>
void encode_calc_header(const Frame& frame, uint16_t token1, uint16_t token2, uint32_t count, uint8_t* h) {
    wire::put_u16(h, token1);
    frame.version.to_wire(h + 2);
    wire::put_u32(h + 6, count);
    wire::put_u32(h + 10, frame.avatar_index);
    frame.avatar_name.to_wire(h + 14);
    wire::put_u32(h + 46, frame.frame_index);
    wire::put_u16(h + 62, token2);
}

// One body part's fields selected by `mask`, in wire order; returns the position after them.
template <typename Part> uint8_t* encode_part(const Part& part, uint32_t mask, uint8_t* q) {
    for_each_calc_field(part, [&](const CalcFieldInfo& f, const auto& value) {
        if (mask & f.bit) {
            q = store_calc_value(q, value);
        }
    });
    return q;
}

} // namespace

int bvh_value_count(int joints, bool with_disp, bool with_ref) {
    return BvhLayout{with_disp, with_ref}.value_count(joints);
}

void encode_bvh(const BvhFrame& frame, std::vector<uint8_t>& out) {
    const size_t count = frame.data_count > kMaxBvhValues ? size_t(kMaxBvhValues) : frame.data_count;
    uint8_t* h = wire::grow(out, kHeaderSize + 4 * count);
    wire::put_u16(h, kBvhToken1);
    frame.version.to_wire(h + 2);
    if (frame.generation == HeaderGeneration::A) {
        wire::put_u32(h + 6, uint32_t(count));
        wire::put_u32(h + 10, frame.with_disp ? 1 : 0);
        wire::put_u32(h + 14, frame.with_ref ? 1 : 0);
        wire::put_u32(h + 18, frame.avatar_index);
        frame.avatar_name.to_wire(h + 22);
        wire::put_u32(h + 54, frame.raw54);
        wire::put_u32(h + 58, frame.frame_index);
    } else {
        wire::put_u16(h + 6, uint16_t(count));
        h[8] = frame.with_disp ? 1 : 0;
        h[9] = frame.with_ref ? 1 : 0;
        wire::put_u32(h + 10, frame.avatar_index);
        frame.avatar_name.to_wire(h + 14);
        wire::put_u32(h + 46, frame.frame_index);
        wire::put_u32(h + 50, frame.raw50);
        // An explicit timecode wins over the raw field, so callers can set either.
        wire::put_u32(h + 54, frame.timecode ? frame.timecode->pack() : frame.raw54);
        wire::put_u32(h + 58, frame.raw58);
    }
    wire::put_u16(h + 62, kBvhToken2);
    wire::store_floats(h + kHeaderSize, frame.values.data(), count);
    if (frame.generation == HeaderGeneration::C) {
        // Trailing sections: the rigid bodies, and grounding data when flagged.
        bool grounding = frame.version >= kVersionGenCGrounding && (frame.raw58 & 0x40000000u);
        encode_gen_c_sections(frame.gen_c, grounding, out);
    }
}

void encode_bvh_string(const BvhFrame& frame, std::vector<uint8_t>& out, bool crlf) {
    char text[48];
    int n = std::snprintf(text, sizeof text, "%u ", frame.avatar_index);
    out.insert(out.end(), text, text + n);
    std::string_view name = frame.avatar_name.view();
    out.insert(out.end(), name.begin(), name.end());
    const size_t count = frame.data_count > kMaxBvhValues ? size_t(kMaxBvhValues) : frame.data_count;
    for (size_t i = 0; i < count; ++i) {
        n = std::snprintf(text, sizeof text, " %.9g", double(frame.values[i]));
        out.insert(out.end(), text, text + n);
    }
    static constexpr char kEnd[] = " ||\r\n";
    out.insert(out.end(), kEnd, kEnd + (crlf ? 5 : 3));
}

void encode_calc(const CalcFrame& frame, std::vector<uint8_t>& out) {
    const int block = calc_block_size(frame.category, frame.mask);
    const int parts = frame.body_count > kMaxCalcBodyParts ? kMaxCalcBodyParts : frame.body_count;
    // Category 1 is laid out from the parts; other categories keep data_size and zero bytes.
    const uint32_t data_size = frame.category == 1 ? uint32_t(block * parts) : frame.data_size;
    uint8_t* h = wire::grow(out, kHeaderSize + data_size);
    encode_calc_header(frame, kCalcToken1, kCalcToken2, data_size, h);
    wire::put_u32(h + 50, frame.category);
    wire::put_u32(h + 54, frame.mask);
    wire::put_u32(h + 58, frame.reserved);
    if (frame.category != 1) {
        return;
    }
    uint8_t* q = h + kHeaderSize;
    for (int i = 0; i < parts; ++i) {
        q = encode_part(frame.parts[size_t(i)], frame.mask, q);
    }
}

void encode_calc_legacy(const LegacyCalcFrame& frame, std::vector<uint8_t>& out) {
    const int bones = frame.bone_count > kMaxCalcBodyParts ? kMaxCalcBodyParts : frame.bone_count;
    const int extra = frame.extra_count > 15 ? 15 : (frame.extra_count < 0 ? 0 : frame.extra_count);
    const uint32_t count = uint32_t(16 * (bones < 0 ? 0 : bones) + extra);
    uint8_t* h = wire::grow(out, kHeaderSize + 4 * size_t(count));
    encode_calc_header(frame, kLegacyCalcToken1, kLegacyCalcToken2, count, h);
    uint8_t* q = h + kHeaderSize;
    for (int i = 0; i < bones; ++i) {
        q = encode_part(frame.bones[size_t(i)], kLegacyCalcAllFields, q);
    }
    for (int i = 0; i < extra; ++i, q += 4) {
        wire::put_f32(q, frame.extra[size_t(i)]);
    }
}

} // namespace axis
