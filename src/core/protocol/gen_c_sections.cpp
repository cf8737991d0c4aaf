#include "gen_c_sections.h"

#include "byte_io.h"

namespace axis {

int studio_bone_joint(uint32_t id) {
    // protocol.md §2.4.1: body ids, then fingers in blocks of thumb 1-3, end site, and for index,
    // middle, ring, pinky: InHand, 1, 2, 3, end site.
    static const int body[21] = {0, 1, 2, 3, 4, 5, 6, 13, 14, 15, 16, 36, 37, 38, 39, 12, 10, -1, 9, 8, 7};
    if (id < 21) {
        return body[id];
    }
    if (id == 145) {
        return 11; // Neck1
    }
    auto finger = [](uint32_t rel, int first_joint) {
        if (rel < 3) {
            return first_joint + int(rel); // thumb 1..3
        }
        if (rel == 3) {
            return -1;
        }
        uint32_t k = rel - 4; // 5 per finger: InHand, 1, 2, 3, end site
        if (k % 5 == 4 || k / 5 >= 4) {
            return -1;
        }
        return first_joint + 3 + int(k / 5) * 4 + int(k % 5);
    };
    if (id >= 25 && id <= 47) {
        return finger(id - 25, 17);
    }
    if (id >= 56 && id <= 78) {
        return finger(id - 56, 40);
    }
    return -1;
}

size_t gen_c_sections_size(const GenCSections& s, bool grounding) {
    size_t n = 4 + kRigidBodyRecordSize * s.rigid_count;
    if (grounding) {
        size_t bones = 0;
        for (uint64_t w : s.grounded_bits) {
            bones += size_t(__builtin_popcountll(w));
        }
        n += 4 + kGroundablePointRecordSize * s.point_count + 4 + 4 * bones;
    }
    return n;
}

bool decode_gen_c_sections(const uint8_t* p, size_t size, size_t offset, bool grounding, GenCSections& out) {
    out.clear();
    auto damaged = [&out] {
        out.clear();
        out.damaged = true;
        return false;
    };
    size_t at = offset;
    if (size < at + 4) {
        return damaged();
    }
    const uint32_t rigid = wire::u32(p + at);
    at += 4;
    if (rigid > (size - at) / kRigidBodyRecordSize) {
        return damaged();
    }
    out.rigid_total = rigid;
    for (uint32_t i = 0; i < rigid; ++i, at += kRigidBodyRecordSize) {
        if (i >= kKeptRigidBodies) {
            continue;
        }
        const uint8_t* r = p + at;
        RigidBody& b = out.rigid[i];
        b.id = int32_t(wire::u32(r));
        b.unknown4 = wire::u32(r + 4);
        b.studio_bone = wire::u32(r + 8);
        b.status = int32_t(wire::u32(r + 12));
        b.position = {wire::f32(r + 16), wire::f32(r + 20), wire::f32(r + 24)};
        b.rotation = glm::quat(wire::f32(r + 40), wire::f32(r + 28), wire::f32(r + 32), wire::f32(r + 36));
        ++out.rigid_count;
    }
    if (!grounding) {
        return true;
    }
    if (size < at + 4) {
        return damaged();
    }
    const uint32_t points = wire::u32(p + at);
    at += 4;
    if (points > (size - at) / kGroundablePointRecordSize) {
        return damaged();
    }
    for (uint32_t i = 0; i < points; ++i, at += kGroundablePointRecordSize) {
        if (i >= kKeptGroundablePoints) {
            continue;
        }
        GroundablePoint& g = out.points[i];
        g.studio_bone = wire::u32(p + at);
        g.lowest_index = wire::u32(p + at + 4);
        wire::load_floats(p + at + 8, g.values.data(), g.values.size());
        ++out.point_count;
    }
    if (size < at + 4) {
        return damaged();
    }
    const uint32_t bones = wire::u32(p + at);
    at += 4;
    if (bones > (size - at) / 4) {
        return damaged();
    }
    out.point_total = points;
    out.grounded_total = bones;
    out.has_grounding = true;
    for (uint32_t i = 0; i < bones; ++i, at += 4) {
        const uint32_t bone = wire::u32(p + at);
        if (bone < 256) {
            out.grounded_bits[bone >> 6] |= uint64_t(1) << (bone & 63);
        }
    }
    return true;
}

void encode_gen_c_sections(const GenCSections& s, bool grounding, std::vector<uint8_t>& out) {
    uint8_t* q = wire::grow(out, gen_c_sections_size(s, grounding));
    wire::put_u32(q, s.rigid_count);
    q += 4;
    for (uint32_t i = 0; i < s.rigid_count; ++i, q += kRigidBodyRecordSize) {
        const RigidBody& b = s.rigid[i];
        wire::put_u32(q, uint32_t(b.id));
        wire::put_u32(q + 4, b.unknown4);
        wire::put_u32(q + 8, b.studio_bone);
        wire::put_u32(q + 12, uint32_t(b.status));
        const float v[7] = {b.position.x, b.position.y, b.position.z, b.rotation.x,
                            b.rotation.y, b.rotation.z, b.rotation.w};
        for (int k = 0; k < 7; ++k) {
            wire::put_f32(q + 16 + 4 * k, v[k]);
        }
    }
    if (!grounding) {
        return;
    }
    wire::put_u32(q, s.point_count);
    q += 4;
    for (uint32_t i = 0; i < s.point_count; ++i, q += kGroundablePointRecordSize) {
        wire::put_u32(q, s.points[i].studio_bone);
        wire::put_u32(q + 4, s.points[i].lowest_index);
        for (size_t k = 0; k < 30; ++k) {
            wire::put_f32(q + 8 + 4 * k, s.points[i].values[k]);
        }
    }
    uint8_t* count = q;
    q += 4;
    uint32_t bones = 0;
    for (uint32_t bone = 0; bone < 256; ++bone) {
        if (s.grounded(bone)) {
            wire::put_u32(q, bone);
            q += 4;
            ++bones;
        }
    }
    wire::put_u32(count, bones);
}

} // namespace axis
