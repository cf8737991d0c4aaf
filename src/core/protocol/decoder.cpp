#include "decoder.h"

#include "byte_io.h"
#include "calc_fields.h"

#include <cstdio>
#include <cstring>

namespace axis {

namespace {

bool fail(std::string* error, const char* message) {
    if (error) {
        *error = message;
    }
    return false;
}

void decode_name(const uint8_t* field, AvatarName& name) {
    name.from_wire(field);
}

// True when `p` starts with a whole 64-byte header between these tokens; else says which of the
// two it lacks, naming the frame `kind`.
bool check_header(const uint8_t* p, size_t size, uint16_t token1, uint16_t token2, const char* kind,
                  std::string* error) {
    if (size >= kHeaderSize && wire::u16(p) == token1 && wire::u16(p + 62) == token2) {
        return true;
    }
    if (error) {
        char text[96];
        if (size < kHeaderSize) {
            std::snprintf(text, sizeof text, "%s frame shorter than its 64-byte header", kind);
        } else {
            std::snprintf(text, sizeof text, "not a %s frame (tokens 0x%04X/0x%04X missing)", kind,
                          unsigned(token1), unsigned(token2));
        }
        *error = text;
    }
    return false;
}

// The header fields both Calc kinds have at the same offsets (docs/protocol.md §4.1, §4.2).
template <typename Frame> void decode_calc_header(const uint8_t* p, Frame& out) {
    out.version = Version::from_wire(p + 2);
    out.avatar_index = wire::u32(p + 10);
    decode_name(p + 14, out.avatar_name);
    out.frame_index = wire::u32(p + 46);
}

} // namespace

bool decode_bvh(const uint8_t* p, size_t size, BvhFrame& out, std::string* error) {
    if (!check_header(p, size, kBvhToken1, kBvhToken2, "BVH", error)) {
        return false;
    }
    const Version version = Version::from_wire(p + 2);
    if (version.major > 2) {
        return fail(error, "BVH frame version above 2.x");
    }
    const bool gen_a = version < kVersionAxisNeuron;
    const uint32_t count = gen_a ? wire::u32(p + 6) : wire::u16(p + 6);
    if (count > uint32_t(kMaxBvhValues)) {
        return fail(error, "BVH DataCount larger than any known layout");
    }
    if (size < kHeaderSize + 4 * size_t(count)) {
        return fail(error, "BVH frame shorter than 64 + 4 * DataCount");
    }
    if (gen_a) {
        // Generation A (docs/protocol.md §2.3): wider fields, no frame index.
        out.generation = HeaderGeneration::A;
        out.with_disp = wire::u32(p + 10) != 0;
        out.with_ref = wire::u32(p + 14) != 0;
        out.avatar_index = wire::u32(p + 18);
        decode_name(p + 22, out.avatar_name);
        out.frame_index = wire::u32(p + 58); // where NDR b18 takes it from when up-converting
        out.raw50 = 0;
        out.raw54 = wire::u32(p + 54);
        out.raw58 = wire::u32(p + 58);
        out.timecode.reset();
    } else {
        out.generation = version < kVersionGenC ? HeaderGeneration::B : HeaderGeneration::C;
        out.with_disp = p[8] != 0;
        out.with_ref = p[9] != 0;
        out.avatar_index = wire::u32(p + 10);
        decode_name(p + 14, out.avatar_name);
        out.frame_index = wire::u32(p + 46);
        out.raw50 = wire::u32(p + 50);
        out.raw54 = wire::u32(p + 54);
        out.raw58 = wire::u32(p + 58);
        // Gen C with bit 31 of u32@58: u32@54 is a wall-clock time, not a timecode (§2.4).
        if (out.generation == HeaderGeneration::C && version >= Version{2, 1, 0, 3} && (out.raw58 >> 31)) {
            out.timecode.reset();
        } else {
            out.timecode = Timecode::unpack(out.raw54);
        }
    }
    out.kind = FrameKind::Bvh;
    out.version = version;
    out.data_count = uint16_t(count);
    wire::load_floats(p + kHeaderSize, out.values.data(), count);
    if (out.generation == HeaderGeneration::C) {
        // Damaged counts only lose the sections (gen_c.damaged), never the pose.
        decode_gen_c_sections(p, size, kHeaderSize + 4 * size_t(count),
                              version >= kVersionGenCGrounding && (out.raw58 & 0x40000000u), out.gen_c);
    } else if (out.gen_c.rigid_total || out.gen_c.has_grounding || out.gen_c.damaged) {
        out.gen_c.clear();
    }
    return true;
}

bool decode_calc(const uint8_t* p, size_t size, CalcFrame& out, std::string* error) {
    if (!check_header(p, size, kCalcToken1, kCalcToken2, "Calc", error)) {
        return false;
    }
    const uint32_t data_size = wire::u32(p + 6);
    if (size < kHeaderSize + size_t(data_size)) {
        return fail(error, "Calc frame shorter than 64 + data_size");
    }
    const uint32_t category = wire::u32(p + 50);
    const uint32_t mask = wire::u32(p + 54);
    int body_count = 0;
    if (category == 1) {
        const int block = calc_block_size(category, mask);
        if (block == 0 ? data_size != 0 : data_size % uint32_t(block) != 0) {
            return fail(error, "Calc data_size is not a whole number of body-part blocks for its mask");
        }
        body_count = block ? int(data_size / uint32_t(block)) : 0;
        if (body_count > kMaxCalcBodyParts) {
            return fail(error, "Calc frame with more than 60 body parts");
        }
    }
    decode_calc_header(p, out);
    out.data_size = data_size;
    out.category = category;
    out.mask = mask;
    out.reserved = wire::u32(p + 58);
    out.body_count = body_count;
    const uint8_t* q = p + kHeaderSize;
    const uint32_t fields = mask & 0xFF;
    if (calc_body_part_is_wire_layout() && (fields == 0xFE || fields == 0xFF)) {
        // The usual masks: every field present (but maybe the first), so each block is one copy.
        constexpr size_t kAll = size_t(calc_fields_bytes(kCalcFields, 0xFF));
        constexpr size_t kFirst = size_t(calc_field_bytes(kCalcFields[0]));
        for (int i = 0; i < body_count; ++i) {
            uint8_t* part = reinterpret_cast<uint8_t*>(&out.parts[size_t(i)]);
            if (fields == 0xFF) {
                std::memcpy(part, q, kAll);
                q += kAll;
            } else {
                out.parts[size_t(i)].unknown01 = 0;
                std::memcpy(part + kFirst, q, kAll - kFirst);
                q += kAll - kFirst;
            }
        }
        return true;
    }
    for (int i = 0; i < body_count; ++i) {
        CalcBodyPart& part = out.parts[size_t(i)];
        part = CalcBodyPart{};
        for_each_calc_field(part, [&](const CalcFieldInfo& f, auto& value) {
            if (mask & f.bit) {
                q = load_calc_value(q, value);
            }
        });
    }
    return true;
}

bool decode_calc_legacy(const uint8_t* p, size_t size, LegacyCalcFrame& out, std::string* error) {
    if (!check_header(p, size, kLegacyCalcToken1, kLegacyCalcToken2, "legacy Calc", error)) {
        return false;
    }
    const uint32_t count = wire::u32(p + 6);
    if (count > uint32_t(kMaxCalcBodyParts * 16 + 15)) {
        return fail(error, "legacy Calc DataCount larger than 60 bones");
    }
    if (size < kHeaderSize + 4 * size_t(count)) {
        return fail(error, "legacy Calc frame shorter than 64 + 4 * DataCount");
    }
    decode_calc_header(p, out);
    out.data_count = count;
    out.bone_count = int(count / 16);
    out.extra_count = int(count % 16);
    const uint8_t* q = p + kHeaderSize;
    for (int i = 0; i < out.bone_count; ++i) {
        for_each_calc_field(out.bones[size_t(i)],
                            [&q](const CalcFieldInfo&, auto& value) { q = load_calc_value(q, value); });
    }
    for (int i = 0; i < out.extra_count; ++i, q += 4) {
        out.extra[size_t(i)] = wire::f32(q);
    }
    return true;
}

namespace {

// `get` applied to the member that holds the frame; every kind has the header fields.
template <typename Get> auto from_header(const AnyFrame& frame, Get get) {
    switch (frame.kind) {
    case FrameKind::Calc:
        return get(frame.calc);
    case FrameKind::CalcLegacy:
        return get(frame.legacy);
    default:
        return get(frame.bvh);
    }
}

} // namespace

uint32_t AnyFrame::avatar_index() const {
    return from_header(*this, [](const auto& f) { return f.avatar_index; });
}

std::string_view AnyFrame::avatar_name() const {
    return from_header(*this, [](const auto& f) { return f.avatar_name.view(); });
}

uint32_t AnyFrame::frame_index() const {
    return from_header(*this, [](const auto& f) { return f.frame_index; });
}

bool decode(const RawFrame& raw, AnyFrame& out, std::string* error) {
    bool ok = false;
    switch (raw.kind) {
    case FrameKind::Bvh:
        ok = decode_bvh(raw.data, raw.size, out.bvh, error);
        break;
    case FrameKind::BvhString:
        ok = decode_bvh_string(raw.data, raw.size, out.bvh, error);
        break;
    case FrameKind::Calc:
        ok = decode_calc(raw.data, raw.size, out.calc, error);
        break;
    case FrameKind::CalcLegacy:
        ok = decode_calc_legacy(raw.data, raw.size, out.legacy, error);
        break;
    }
    if (ok) {
        out.kind = raw.kind;
    }
    return ok;
}

} // namespace axis
