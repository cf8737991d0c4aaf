#include "decoder.h"

#include "byte_io.h"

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

// True when CalcBodyPart's members sit exactly like a 0xFF-mask block on the wire (little-endian,
// no padding), so whole blocks can be copied at once.
bool wire_layout_matches() {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    static const bool matches = [] {
        CalcBodyPart part;
        auto at = [&part](const void* member) {
            return static_cast<const uint8_t*>(member) - reinterpret_cast<const uint8_t*>(&part);
        };
        return sizeof(CalcBodyPart) == 88 && at(&part.unknown01) == 0 && at(&part.sensor_quat) == 4 &&
               at(&part.gyro) == 20 && at(&part.accel) == 32 && at(&part.velocity) == 44 &&
               at(&part.position) == 56 && at(&part.bone_quat) == 68 && at(&part.lost) == 84;
    }();
    return matches;
#else
    return false;
#endif
}

} // namespace

bool decode_bvh(const uint8_t* p, size_t size, BvhFrame& out, std::string* error) {
    if (size < kHeaderSize) {
        return fail(error, "BVH frame shorter than its 64-byte header");
    }
    if (wire::u16(p) != kBvhToken1 || wire::u16(p + 62) != kBvhToken2) {
        return fail(error, "not a BVH frame (tokens 0xDDFF/0xEEFF missing)");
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
    if (size < kHeaderSize) {
        return fail(error, "Calc frame shorter than its 64-byte header");
    }
    if (wire::u16(p) != kCalcToken1 || wire::u16(p + 62) != kCalcToken2) {
        return fail(error, "not a Calc frame (tokens 0xDCCF/0xECCF missing)");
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
    out.version = Version::from_wire(p + 2);
    out.data_size = data_size;
    out.avatar_index = wire::u32(p + 10);
    decode_name(p + 14, out.avatar_name);
    out.frame_index = wire::u32(p + 46);
    out.category = category;
    out.mask = mask;
    out.reserved = wire::u32(p + 58);
    out.body_count = body_count;
    const uint8_t* q = p + kHeaderSize;
    const uint32_t fields = mask & 0xFF;
    if (wire_layout_matches() && (fields == 0xFE || fields == 0xFF)) {
        // The usual masks: every field present, so each block is one fixed-size copy.
        for (int i = 0; i < body_count; ++i) {
            CalcBodyPart& part = out.parts[size_t(i)];
            if (fields == 0xFF) {
                std::memcpy(&part, q, 88);
                q += 88;
            } else {
                part.unknown01 = 0;
                std::memcpy(&part.sensor_quat, q, 84);
                q += 84;
            }
        }
        return true;
    }
    auto vec3 = [&q]() {
        glm::vec3 v(wire::f32(q), wire::f32(q + 4), wire::f32(q + 8));
        q += 12;
        return v;
    };
    auto vec4 = [&q]() {
        glm::vec4 v(wire::f32(q), wire::f32(q + 4), wire::f32(q + 8), wire::f32(q + 12));
        q += 16;
        return v;
    };
    for (int i = 0; i < body_count; ++i) {
        CalcBodyPart& part = out.parts[size_t(i)];
        part = CalcBodyPart{};
        if (mask & kCalcUnknown01) {
            part.unknown01 = wire::u32(q);
            q += 4;
        }
        if (mask & kCalcSensorQuat) {
            part.sensor_quat = vec4();
        }
        if (mask & kCalcGyro) {
            part.gyro = vec3();
        }
        if (mask & kCalcAccel) {
            part.accel = vec3();
        }
        if (mask & kCalcVelocity) {
            part.velocity = vec3();
        }
        if (mask & kCalcPosition) {
            part.position = vec3();
        }
        if (mask & kCalcBoneQuat) {
            part.bone_quat = vec4();
        }
        if (mask & kCalcLost) {
            part.lost = wire::u32(q);
            q += 4;
        }
    }
    return true;
}

bool decode_calc_legacy(const uint8_t* p, size_t size, LegacyCalcFrame& out, std::string* error) {
    if (size < kHeaderSize) {
        return fail(error, "legacy Calc frame shorter than its 64-byte header");
    }
    if (wire::u16(p) != kLegacyCalcToken1 || wire::u16(p + 62) != kLegacyCalcToken2) {
        return fail(error, "not a legacy Calc frame (tokens 0x88FF/0x99FF missing)");
    }
    const uint32_t count = wire::u32(p + 6);
    if (count > uint32_t(kMaxCalcBodyParts * 16 + 15)) {
        return fail(error, "legacy Calc DataCount larger than 60 bones");
    }
    if (size < kHeaderSize + 4 * size_t(count)) {
        return fail(error, "legacy Calc frame shorter than 64 + 4 * DataCount");
    }
    out.version = Version::from_wire(p + 2);
    out.data_count = count;
    out.avatar_index = wire::u32(p + 10);
    decode_name(p + 14, out.avatar_name);
    out.frame_index = wire::u32(p + 46);
    out.bone_count = int(count / 16);
    out.extra_count = int(count % 16);
    const uint8_t* q = p + kHeaderSize;
    auto f = [&q]() {
        float v = wire::f32(q);
        q += 4;
        return v;
    };
    for (int i = 0; i < out.bone_count; ++i) {
        LegacyCalcBone& b = out.bones[size_t(i)];
        b.position = {f(), f(), f()};
        b.velocity = {f(), f(), f()};
        b.quat_wxyz = {f(), f(), f(), f()};
        b.accel = {f(), f(), f()};
        b.gyro = {f(), f(), f()};
    }
    for (int i = 0; i < out.extra_count; ++i) {
        out.extra[size_t(i)] = f();
    }
    return true;
}

uint32_t AnyFrame::avatar_index() const {
    switch (kind) {
    case FrameKind::Calc:
        return calc.avatar_index;
    case FrameKind::CalcLegacy:
        return legacy.avatar_index;
    default:
        return bvh.avatar_index;
    }
}

std::string_view AnyFrame::avatar_name() const {
    switch (kind) {
    case FrameKind::Calc:
        return calc.avatar_name.view();
    case FrameKind::CalcLegacy:
        return legacy.avatar_name.view();
    default:
        return bvh.avatar_name.view();
    }
}

uint32_t AnyFrame::frame_index() const {
    switch (kind) {
    case FrameKind::Calc:
        return calc.frame_index;
    case FrameKind::CalcLegacy:
        return legacy.frame_index;
    default:
        return bvh.frame_index;
    }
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
