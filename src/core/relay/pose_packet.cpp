#include "pose_packet.h"

#include "bit_stream.h"
#include "core/protocol/byte_io.h"
#include "smallest_three.h"

#include <cmath>
#include <cstring>

namespace axis::relay {

namespace {

bool fail(std::string* error, const char* why) {
    if (error) {
        *error = why;
    }
    return false;
}

bool put_position(uint8_t* p, const glm::vec3& cm) {
    bool clamped = false;
    for (int c = 0; c < 3; ++c) {
        const float steps = cm[c] / kPositionStepCm;
        int32_t v = 0;
        if (!std::isfinite(steps)) {
            clamped = true;
        } else if (steps > float(kPositionMax)) {
            v = kPositionMax, clamped = true;
        } else if (steps < -float(kPositionMax)) {
            v = -kPositionMax, clamped = true;
        } else {
            v = int32_t(std::lround(steps));
        }
        const uint32_t u = uint32_t(v);
        p[3 * c] = uint8_t(u);
        p[3 * c + 1] = uint8_t(u >> 8);
        p[3 * c + 2] = uint8_t(u >> 16);
    }
    return clamped;
}

glm::vec3 get_position(const uint8_t* p) {
    glm::vec3 out;
    for (int c = 0; c < 3; ++c) {
        uint32_t u = uint32_t(p[3 * c]) | uint32_t(p[3 * c + 1]) << 8 | uint32_t(p[3 * c + 2]) << 16;
        const int32_t v = int32_t(u << 8) >> 8; // sign-extend 24 bits
        out[c] = float(v) * kPositionStepCm;
    }
    return out;
}

void set_vec3(float* v, const glm::vec3& x) {
    v[0] = x.x;
    v[1] = x.y;
    v[2] = x.z;
}

} // namespace

size_t encode_pose_packet(const BvhFrame& frame, uint8_t slot, RotationOrder order, uint8_t* out,
                          bool* clamped) {
    const bool ref = frame.with_ref;
    const size_t size = pose_packet_size(kBoneCount, ref);
    out[0] = kPoseType;
    out[1] = uint8_t((slot & kSlotMask) | (ref ? kSlotWithRef : 0));
    wire::put_u32(out + 2, frame.frame_index);
    wire::put_u32(out + 6, frame.timecode ? frame.timecode->pack() : 0);
    size_t p = kPoseHeaderBytes;
    bool clamp = put_position(out + p, frame.position(0));
    p += kPositionBytes;
    if (ref) {
        clamp |= put_position(out + p, frame.reference_position());
        p += kPositionBytes;
    }
    BitWriter bits(out + p);
    if (ref) {
        bits.write(pack_smallest_three(euler_to_quat(frame.reference_euler(), order), kRotationLevels),
                   kBitsPerRotation);
    }
    glm::quat q[kBoneCount];
    frame.rotations(q, kBoneCount, order);
    for (int b = 0; b < kBoneCount; ++b) {
        bits.write(pack_smallest_three(q[b], kRotationLevels), kBitsPerRotation);
    }
    bits.flush();
    if (clamped) {
        *clamped = clamp;
    }
    return size;
}

int pose_packet_slot(const uint8_t* data, size_t size) {
    return size >= kPoseHeaderBytes && data[0] == kPoseType ? int(data[1] & kSlotMask) : -1;
}

size_t pose_packet_claimed_size(const uint8_t* data, size_t size) {
    if (size < 2 || data[0] != kPoseType) {
        return 0;
    }
    return pose_packet_size(kBoneCount, (data[1] & kSlotWithRef) != 0);
}

bool decode_pose_packet(const uint8_t* data, size_t size, const RosterEntry& entry, RotationOrder order,
                        BvhFrame& out, std::string* error) {
    if (size < kPoseHeaderBytes || data[0] != kPoseType) {
        return fail(error, "not a pose packet");
    }
    if (size != pose_packet_size(kBoneCount, entry.with_ref) ||
        ((data[1] & kSlotWithRef) != 0) != entry.with_ref) {
        return fail(error, "pose packet size does not match its roster entry");
    }
    out.kind = FrameKind::Bvh;
    // The header layout the version implies, as the decoder reads it (§2.1): string frames (no
    // version) come back as generation A, 2.x as generation C without sections.
    out.generation = entry.version < kVersionAxisNeuron ? HeaderGeneration::A
                     : entry.version < kVersionGenC     ? HeaderGeneration::B
                                                        : HeaderGeneration::C;
    out.version = entry.version;
    out.with_disp = entry.with_disp;
    out.with_ref = entry.with_ref;
    out.data_count = uint16_t(out.layout().value_count(kBoneCount));
    out.avatar_index = entry.avatar_index;
    out.avatar_name = entry.name;
    out.frame_index = wire::u32(data + 2);
    out.raw50 = entry.raw50;
    out.raw54 = wire::u32(data + 6);
    out.raw58 = 0;
    out.timecode = Timecode::unpack(out.raw54);
    if (out.generation == HeaderGeneration::A) {
        out.raw50 = 0;
        out.raw54 = 0; // generation A has no timecode
        out.raw58 = out.frame_index;
        out.timecode.reset();
    }
    out.gen_c.clear();

    const BvhLayout layout = out.layout();
    float* v = out.values.data();
    size_t p = kPoseHeaderBytes;
    set_vec3(v + layout.offset(0), get_position(data + p));
    p += kPositionBytes;
    if (entry.with_ref) {
        set_vec3(v, get_position(data + p));
        p += kPositionBytes;
    }
    BitReader bits(data + p, size - p);
    glm::quat q;
    bool valid = true;
    if (entry.with_ref) {
        valid &= unpack_smallest_three(bits.read(kBitsPerRotation), kRotationLevels, q);
        set_vec3(v + 3, quat_to_euler(q, order));
    }
    for (int b = 0; b < kBoneCount; ++b) {
        valid &= unpack_smallest_three(bits.read(kBitsPerRotation), kRotationLevels, q);
        set_vec3(v + layout.rotation_offset(b), quat_to_euler(q, order));
        if (entry.with_disp && b > 0) {
            set_vec3(v + layout.offset(b), entry.offsets[size_t(b)]);
        }
    }
    if (bits.overrun()) {
        return fail(error, "pose packet truncated");
    }
    if (!valid) {
        return fail(error, "pose packet holds a value that is no rotation");
    }
    return true;
}

} // namespace axis::relay
