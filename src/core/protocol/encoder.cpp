#include "encoder.h"

#include "byte_io.h"

#include <cstdio>

namespace axis {

namespace {

// Appends the little-endian fields of Calc body-part blocks, in wire order.
struct BodyWriter {
    uint8_t* q;
    void f32(float v) {
        wire::put_f32(q, v);
        q += 4;
    }
    void u32(uint32_t v) {
        wire::put_u32(q, v);
        q += 4;
    }
    void vec3(const glm::vec3& v) {
        f32(v.x);
        f32(v.y);
        f32(v.z);
    }
    void vec4(const glm::vec4& v) {
        vec3(glm::vec3(v));
        f32(v.w);
    }
};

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
    wire::put_u16(h, kCalcToken1);
    frame.version.to_wire(h + 2);
    wire::put_u32(h + 6, data_size);
    wire::put_u32(h + 10, frame.avatar_index);
    frame.avatar_name.to_wire(h + 14);
    wire::put_u32(h + 46, frame.frame_index);
    wire::put_u32(h + 50, frame.category);
    wire::put_u32(h + 54, frame.mask);
    wire::put_u32(h + 58, frame.reserved);
    wire::put_u16(h + 62, kCalcToken2);
    if (frame.category != 1) {
        return;
    }
    BodyWriter w{h + kHeaderSize};
    for (int i = 0; i < parts; ++i) {
        const CalcBodyPart& part = frame.parts[size_t(i)];
        if (frame.mask & kCalcUnknown01) {
            w.u32(part.unknown01);
        }
        if (frame.mask & kCalcSensorQuat) {
            w.vec4(part.sensor_quat);
        }
        if (frame.mask & kCalcGyro) {
            w.vec3(part.gyro);
        }
        if (frame.mask & kCalcAccel) {
            w.vec3(part.accel);
        }
        if (frame.mask & kCalcVelocity) {
            w.vec3(part.velocity);
        }
        if (frame.mask & kCalcPosition) {
            w.vec3(part.position);
        }
        if (frame.mask & kCalcBoneQuat) {
            w.vec4(part.bone_quat);
        }
        if (frame.mask & kCalcLost) {
            w.u32(part.lost);
        }
    }
}

void encode_calc_legacy(const LegacyCalcFrame& frame, std::vector<uint8_t>& out) {
    const int bones = frame.bone_count > kMaxCalcBodyParts ? kMaxCalcBodyParts : frame.bone_count;
    const int extra = frame.extra_count > 15 ? 15 : (frame.extra_count < 0 ? 0 : frame.extra_count);
    const uint32_t count = uint32_t(16 * (bones < 0 ? 0 : bones) + extra);
    uint8_t* h = wire::grow(out, kHeaderSize + 4 * size_t(count));
    wire::put_u16(h, kLegacyCalcToken1);
    frame.version.to_wire(h + 2);
    wire::put_u32(h + 6, count);
    wire::put_u32(h + 10, frame.avatar_index);
    frame.avatar_name.to_wire(h + 14);
    wire::put_u32(h + 46, frame.frame_index);
    wire::put_u16(h + 62, kLegacyCalcToken2);
    BodyWriter w{h + kHeaderSize};
    for (int i = 0; i < bones; ++i) {
        const LegacyCalcBone& b = frame.bones[size_t(i)];
        w.vec3(b.position);
        w.vec3(b.velocity);
        w.vec4(b.quat_wxyz); // members x..w hold w, x, y, z
        w.vec3(b.accel);
        w.vec3(b.gyro);
    }
    for (int i = 0; i < extra; ++i) {
        w.f32(frame.extra[size_t(i)]);
    }
}

} // namespace axis
