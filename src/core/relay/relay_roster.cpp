#include "relay_roster.h"

#include "core/protocol/byte_io.h"

#include <cmath>

namespace axis::relay {

namespace {

constexpr size_t kRosterHeader = 1 + 1 + 1 + 1 + 4 + 1;
constexpr uint8_t kFlagDisp = 1, kFlagRef = 2;
constexpr float kOffsetTolerance = 0.001f;

bool fail(std::string* error, const char* why) {
    if (error) {
        *error = why;
    }
    return false;
}

} // namespace

int Roster::find(uint32_t avatar_index) const {
    for (int i = 0; i < count; ++i) {
        if (entries[size_t(i)].avatar_index == avatar_index) {
            return i;
        }
    }
    return -1;
}

bool relayable(const BvhFrame& frame) {
    return (frame.kind == FrameKind::Bvh || frame.kind == FrameKind::BvhString) &&
           frame.data_count == frame.layout().value_count(kBoneCount);
}

void entry_from_frame(const BvhFrame& frame, RosterEntry& out) {
    out.avatar_index = frame.avatar_index;
    out.name = frame.avatar_name;
    out.version = frame.version;
    out.with_disp = frame.with_disp;
    out.with_ref = frame.with_ref;
    out.raw50 = frame.raw50;
    out.offsets.fill(glm::vec3(0));
    if (frame.with_disp) {
        for (int b = 1; b < kBoneCount; ++b) {
            out.offsets[size_t(b)] = frame.position(b);
        }
    }
}

bool entry_matches(const RosterEntry& entry, const BvhFrame& frame) {
    if (entry.avatar_index != frame.avatar_index || !(entry.name == frame.avatar_name) ||
        entry.version != frame.version || entry.with_disp != frame.with_disp ||
        entry.with_ref != frame.with_ref || entry.raw50 != frame.raw50) {
        return false;
    }
    if (frame.with_disp) {
        for (int b = 1; b < kBoneCount; ++b) {
            const glm::vec3 d = frame.position(b) - entry.offsets[size_t(b)];
            // The negated test also catches NaN.
            if (!(std::fabs(d.x) <= kOffsetTolerance && std::fabs(d.y) <= kOffsetTolerance &&
                  std::fabs(d.z) <= kOffsetTolerance)) {
                return false;
            }
        }
    }
    return true;
}

void encode_roster(const Roster& roster, std::vector<uint8_t>& out) {
    out.clear();
    out.push_back(kRosterType);
    out.push_back(kFormatVersion);
    out.push_back(uint8_t(roster.kind));
    out.push_back(uint8_t(roster.order));
    uint8_t b4[4];
    wire::put_f32(b4, roster.rate_hz);
    out.insert(out.end(), b4, b4 + 4);
    out.push_back(uint8_t(roster.count));
    for (int i = 0; i < roster.count; ++i) {
        const RosterEntry& e = roster.entries[size_t(i)];
        wire::put_u32(b4, e.avatar_index);
        out.insert(out.end(), b4, b4 + 4);
        const std::string_view name = e.name.view();
        out.push_back(uint8_t(name.size()));
        out.insert(out.end(), name.begin(), name.end());
        e.version.to_wire(b4);
        out.insert(out.end(), b4, b4 + 4);
        out.push_back(uint8_t((e.with_disp ? kFlagDisp : 0) | (e.with_ref ? kFlagRef : 0)));
        wire::put_u32(b4, e.raw50);
        out.insert(out.end(), b4, b4 + 4);
        if (e.with_disp) {
            for (int b = 1; b < kBoneCount; ++b) {
                for (int c = 0; c < 3; ++c) {
                    wire::put_f32(b4, e.offsets[size_t(b)][c]);
                    out.insert(out.end(), b4, b4 + 4);
                }
            }
        }
    }
}

bool decode_roster(const uint8_t* data, size_t size, Roster& out, std::string* error) {
    if (size > kMaxRosterBytes) {
        return fail(error, "roster too large");
    }
    if (size < kRosterHeader) {
        return fail(error, "roster too short");
    }
    if (data[0] != kRosterType) {
        return fail(error, "not a roster");
    }
    if (data[1] != kFormatVersion) {
        return fail(error, "unsupported relay format version");
    }
    if (data[2] > uint8_t(SkeletonKind::AxisNeuron)) {
        return fail(error, "unknown skeleton kind");
    }
    if (data[3] > uint8_t(RotationOrder::ZYX)) {
        return fail(error, "unknown rotation order");
    }
    out.kind = SkeletonKind(data[2]);
    out.order = RotationOrder(data[3]);
    out.rate_hz = wire::f32(data + 4);
    if (!(out.rate_hz >= 0 && out.rate_hz <= kMaxRateHz)) {
        return fail(error, "rate out of range");
    }
    const int count = data[8];
    if (count > kMaxAvatars) {
        return fail(error, "too many avatars");
    }
    size_t p = kRosterHeader;
    auto need = [&](size_t n) { return size - p >= n; };
    for (int i = 0; i < count; ++i) {
        RosterEntry& e = out.entries[size_t(i)];
        if (!need(5)) {
            return fail(error, "roster truncated");
        }
        e.avatar_index = wire::u32(data + p);
        const size_t name_len = data[p + 4];
        p += 5;
        if (name_len > 32) {
            return fail(error, "avatar name too long");
        }
        if (!need(name_len + 4 + 1 + 4)) {
            return fail(error, "roster truncated");
        }
        e.name.assign(std::string_view(reinterpret_cast<const char*>(data + p), name_len));
        p += name_len;
        e.version = Version::from_wire(data + p);
        if (e.version.major > 2) {
            return fail(error, "unsupported BVH version"); // no frame of it could be rebuilt
        }
        const uint8_t flags = data[p + 4];
        if (flags & ~(kFlagDisp | kFlagRef)) {
            return fail(error, "unknown avatar flags");
        }
        e.with_disp = flags & kFlagDisp;
        e.with_ref = flags & kFlagRef;
        e.raw50 = wire::u32(data + p + 5);
        p += 9;
        e.offsets.fill(glm::vec3(0));
        if (e.with_disp) {
            if (!need(size_t(kBoneCount - 1) * 12)) {
                return fail(error, "roster truncated");
            }
            for (int b = 1; b < kBoneCount; ++b) {
                for (int c = 0; c < 3; ++c) {
                    const float v = wire::f32(data + p);
                    p += 4;
                    if (!(std::fabs(v) <= kMaxOffsetCm)) {
                        return fail(error, "bone offset not finite or out of range");
                    }
                    e.offsets[size_t(b)][c] = v;
                }
            }
        }
        for (int j = 0; j < i; ++j) {
            if (out.entries[size_t(j)].avatar_index == e.avatar_index) {
                return fail(error, "avatar listed twice");
            }
        }
    }
    if (p != size) {
        return fail(error, "bytes left over after the roster");
    }
    out.count = count;
    return true;
}

} // namespace axis::relay
