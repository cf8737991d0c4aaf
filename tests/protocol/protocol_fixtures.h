// Builders for real protocol bytes used by the protocol tests: frames made with the encoders,
// the seed tutorial's captured numbers, and a framer driver that feeds any chunking.
#pragma once

#include "core/protocol/bone_table.h"
#include "core/protocol/decoder.h"
#include "core/protocol/encoder.h"
#include "core/protocol/framer.h"

#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace axis::test {

using Bytes = std::vector<uint8_t>;

inline Bytes from_hex(std::string_view hex) {
    Bytes out;
    int hi = -1;
    for (char c : hex) {
        int v = (c >= '0' && c <= '9')   ? c - '0'
                : (c >= 'a' && c <= 'f') ? c - 'a' + 10
                : (c >= 'A' && c <= 'F') ? c - 'A' + 10
                                         : -1;
        if (v < 0) {
            continue;
        }
        if (hi < 0) {
            hi = v;
        } else {
            out.push_back(uint8_t(hi << 4 | v));
            hi = -1;
        }
    }
    return out;
}

// Deterministic xorshift, so every failure reproduces.
struct Rng {
    uint32_t state;
    explicit Rng(uint32_t seed) : state(seed ? seed : 0x9E3779B9u) {}
    uint32_t next() {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return state;
    }
    float uniform(float lo, float hi) { return lo + (hi - lo) * float(next() % 1000001) / 1000000.0f; }
};

// A BVH frame of the Axis Studio skeleton: rest offsets as positions, pseudo-random Euler angles.
inline BvhFrame make_bvh(bool with_disp, bool with_ref, uint32_t avatar_index = 0,
                         std::string_view name = "chr00", uint32_t frame_index = 1, uint32_t seed = 1,
                         int joints = kBoneCount) {
    BvhFrame f;
    f.version = kVersionAxisStudio;
    f.generation = HeaderGeneration::B;
    f.with_disp = with_disp;
    f.with_ref = with_ref;
    f.avatar_index = avatar_index;
    f.avatar_name.assign(name);
    f.frame_index = frame_index;
    f.raw50 = 1;
    f.data_count = uint16_t(bvh_value_count(joints, with_disp, with_ref));
    Rng rng(seed * 7919u + frame_index);
    const BoneTable& table = bone_table(SkeletonKind::AxisStudio);
    int at = 0;
    if (with_ref) {
        for (int i = 0; i < 6; ++i) {
            f.values[size_t(at++)] = rng.uniform(-10, 10);
        }
    }
    for (int j = 0; j < joints; ++j) {
        if (j == 0 || with_disp) {
            glm::vec3 o = j < kBoneCount ? table.rest_offsets[size_t(j)] : glm::vec3(1, 2, 3);
            f.values[size_t(at++)] = o.x + (j == 0 ? rng.uniform(-5, 5) : 0.0f);
            f.values[size_t(at++)] = o.y;
            f.values[size_t(at++)] = o.z;
        }
        for (int k = 0; k < 3; ++k) {
            f.values[size_t(at++)] = rng.uniform(-179, 179);
        }
    }
    return f;
}

inline Bytes encode(const BvhFrame& f) {
    Bytes out;
    encode_bvh(f, out);
    return out;
}

// Category-1 Calc frame with `parts` body parts and the given mask; every field distinct.
inline CalcFrame make_calc(uint32_t mask, int parts = kBoneCount, uint32_t avatar_index = 0,
                           std::string_view name = "chr00", uint32_t frame_index = 6, uint32_t seed = 3) {
    CalcFrame c;
    c.version = Version{2, 0, 0, 0};
    c.avatar_index = avatar_index;
    c.avatar_name.assign(name);
    c.frame_index = frame_index;
    c.category = 1;
    c.mask = mask;
    c.body_count = parts;
    Rng rng(seed + frame_index);
    for (int i = 0; i < parts; ++i) {
        CalcBodyPart& p = c.parts[size_t(i)];
        if (mask & kCalcUnknown01) {
            p.unknown01 = rng.next();
        }
        if (mask & kCalcSensorQuat) {
            p.sensor_quat = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        }
        if (mask & kCalcGyro) {
            p.gyro = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
        }
        if (mask & kCalcAccel) {
            p.accel = {rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-9, 9)};
        }
        if (mask & kCalcVelocity) {
            p.velocity = {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)};
        }
        if (mask & kCalcPosition) {
            p.position = {rng.uniform(-1, 1), rng.uniform(0, 2), rng.uniform(-1, 1)};
        }
        if (mask & kCalcBoneQuat) {
            p.bone_quat = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        }
        if (mask & kCalcLost) {
            p.lost = rng.next() & 1;
        }
    }
    c.data_size = uint32_t(calc_block_size(1, mask) * parts);
    return c;
}

inline LegacyCalcFrame make_legacy_calc(int bones = kBoneCount, int extra = 2, uint32_t avatar_index = 0,
                                        std::string_view name = "Avatar00", uint32_t frame_index = 9) {
    LegacyCalcFrame c;
    c.version = kVersionGenA;
    c.avatar_index = avatar_index;
    c.avatar_name.assign(name);
    c.frame_index = frame_index;
    c.bone_count = bones;
    c.extra_count = extra;
    c.data_count = uint32_t(16 * bones + extra);
    Rng rng(frame_index + 11);
    for (int i = 0; i < bones; ++i) {
        LegacyCalcBone& b = c.bones[size_t(i)];
        b.position = {rng.uniform(-1, 1), rng.uniform(0, 2), rng.uniform(-1, 1)};
        b.velocity = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        b.quat_wxyz = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        b.accel = {rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-9, 9)};
        b.gyro = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
    }
    for (int i = 0; i < extra; ++i) {
        c.extra[size_t(i)] = float(i % 2);
    }
    return c;
}

// The seed tutorial's Axis Studio frame: its annotated header (TUT p.2) and the 12 payload words
// it prints for Hips and RightUpLeg; the other joints are filled with the PNS rest offsets.
inline Bytes seed_bvh_frame() {
    Bytes b = from_hex("ffdd 01000101 6201 01 00 00000000");
    const char name[32] = "chr00";
    b.insert(b.end(), name, name + 32);
    Bytes tail = from_hex("02000000 01000000 00000000 00000000 ffee"
                          "01df92bf6d2fc1425767e2405bfe27434ac533c3c2d53343"
                          "000030c100a962350000c83202d44540403c8e3f553c25c0");
    b.insert(b.end(), tail.begin(), tail.end());
    const BoneTable& t = bone_table(SkeletonKind::AxisStudio);
    for (int j = 2; j < kBoneCount; ++j) {
        float v[6] = {
            t.rest_offsets[size_t(j)].x, t.rest_offsets[size_t(j)].y, t.rest_offsets[size_t(j)].z, 0, 0, 0};
        const uint8_t* p = reinterpret_cast<const uint8_t*>(v);
        b.insert(b.end(), p, p + sizeof v);
    }
    return b;
}

// The seed tutorial's calc header (TUT p.6) with its first Hips words (9429ee3c ...), 59 parts of
// mask 0xFE; the other words are small deterministic values.
inline Bytes seed_calc_frame() {
    Bytes b = from_hex("cfdc 00000002 5c130000 00000000");
    const char name[32] = "chr00";
    b.insert(b.end(), name, name + 32);
    Bytes tail = from_hex("06000000 01000000 fe000000 00000000 cfec 9429ee3ca83d7e3f608e153c6869e73d");
    b.insert(b.end(), tail.begin(), tail.end());
    while (b.size() < 64 + 4956) {
        size_t word = (b.size() - 64) / 4;
        uint32_t v;
        if (word % 21 == 20) {
            v = uint32_t(word / 21) & 1; // lost flag, a u32
        } else {
            float f = float(word % 97) / 97.0f;
            std::memcpy(&v, &f, 4);
        }
        for (int i = 0; i < 4; ++i) {
            b.push_back(uint8_t(v >> (8 * i)));
        }
    }
    return b;
}

struct FramedOutput {
    std::vector<FrameKind> kinds;
    std::vector<Bytes> frames;
    FramerStats stats;
    size_t buffered = 0;
};

// Feeds `stream` in chunks of size chunk(i) (clamped to what is left) through a fresh framer,
// copying each chunk into a reused scratch buffer that is scribbled over after every drain, as a
// socket buffer would be.
inline FramedOutput run_framer(const Bytes& stream, const std::function<size_t(size_t)>& chunk) {
    FramedOutput out;
    Framer framer;
    Bytes scratch;
    size_t at = 0;
    for (size_t i = 0; at < stream.size(); ++i) {
        size_t n = chunk(i);
        n = n == 0 ? 1 : n;
        n = n > stream.size() - at ? stream.size() - at : n;
        scratch.assign(stream.begin() + long(at), stream.begin() + long(at + n));
        framer.feed(scratch.data(), scratch.size());
        RawFrame raw;
        while (framer.next(raw)) {
            out.kinds.push_back(raw.kind);
            out.frames.emplace_back(raw.data, raw.data + raw.size);
        }
        std::memset(scratch.data(), 0xA5, scratch.size());
        at += n;
    }
    out.stats = framer.stats();
    out.buffered = framer.buffered();
    return out;
}

inline FramedOutput run_whole(const Bytes& stream) {
    size_t n = stream.size();
    return run_framer(stream, [n](size_t) { return n; });
}

inline void append(Bytes& to, const Bytes& from) {
    to.insert(to.end(), from.begin(), from.end());
}
inline void append(Bytes& to, std::string_view text) {
    to.insert(to.end(), text.begin(), text.end());
}

} // namespace axis::test

namespace axis::test {
inline uint32_t wire_u32_at(const Bytes& b, size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}
} // namespace axis::test
