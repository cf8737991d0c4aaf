// The relay roster: round trip, and every kind of hostile roster refused (truncations at every
// length, NaN and huge offsets, unknown versions, kinds, orders and flags, too many or duplicate
// avatars, bytes left over).
#include "core/protocol/byte_io.h"
#include "core/relay/relay_roster.h"
#include "relay/relay_test_util.h"

#include <doctest/doctest.h>

using namespace axis;
using namespace axis::relay;
using namespace axis::test;

namespace {

Roster sample_roster(int avatars) {
    SimulatorConfig sc;
    sc.avatar_count = avatars;
    sc.with_ref = true;
    Roster r;
    r.kind = SkeletonKind::AxisNeuron;
    r.order = RotationOrder::ZXY;
    r.rate_hz = 120;
    for (const BvhFrame& f : simulated_frames(sc, size_t(avatars))) {
        entry_from_frame(f, r.entries[size_t(r.count++)]);
    }
    return r;
}

} // namespace

TEST_CASE("relay roster: round trip") {
    const Roster r = sample_roster(4);
    REQUIRE(r.count == 4);
    std::vector<uint8_t> bytes;
    encode_roster(r, bytes);
    MESSAGE("roster of 4 performers with displacement: " << bytes.size() << " B");
    Roster back;
    std::string error;
    REQUIRE_MESSAGE(decode_roster(bytes.data(), bytes.size(), back, &error), error);
    CHECK(back.kind == r.kind);
    CHECK(back.order == r.order);
    CHECK(back.rate_hz == r.rate_hz);
    REQUIRE(back.count == r.count);
    for (int i = 0; i < r.count; ++i) {
        const RosterEntry &a = r.entries[size_t(i)], &b = back.entries[size_t(i)];
        CHECK(a.avatar_index == b.avatar_index);
        CHECK(a.name == b.name);
        CHECK(a.version == b.version);
        CHECK(a.with_disp == b.with_disp);
        CHECK(a.with_ref == b.with_ref);
        CHECK(a.raw50 == b.raw50);
        CHECK(a.offsets == b.offsets);
        CHECK(back.find(a.avatar_index) == i);
    }
    CHECK(back.find(999) == -1);
    // The largest roster stays within the decoder's limit.
    Roster big = sample_roster(1);
    for (int i = 1; i < kMaxAvatars; ++i) {
        big.entries[size_t(i)] = big.entries[0];
        big.entries[size_t(i)].avatar_index = uint32_t(i);
        big.entries[size_t(i)].name.assign("a performer with a name of 32 b");
    }
    big.count = kMaxAvatars;
    encode_roster(big, bytes);
    CHECK(bytes.size() <= kMaxRosterBytes);
    CHECK(decode_roster(bytes.data(), bytes.size(), back));
    CHECK(back.count == kMaxAvatars);
}

TEST_CASE("relay roster: hostile rosters are refused") {
    const Roster r = sample_roster(2);
    std::vector<uint8_t> good;
    encode_roster(r, good);
    Roster out;
    std::string error;
    for (size_t n = 0; n < good.size(); ++n) {
        CHECK_FALSE(decode_roster(good.data(), n, out, &error));
    }
    auto refused = [&](std::vector<uint8_t> bytes, const char* why) {
        std::string e;
        CHECK_FALSE(decode_roster(bytes.data(), bytes.size(), out, &e));
        CHECK(e == why);
    };
    std::vector<uint8_t> b = good;
    b.push_back(0);
    refused(b, "bytes left over after the roster");
    b = good;
    b[0] = kPoseType;
    refused(b, "not a roster");
    b = good;
    b[1] = kFormatVersion + 1;
    refused(b, "unsupported relay format version");
    b = good;
    b[2] = 2;
    refused(b, "unknown skeleton kind");
    b = good;
    b[3] = 6;
    refused(b, "unknown rotation order");
    b = good;
    wire::put_f32(b.data() + 4, std::nanf(""));
    refused(b, "rate out of range");
    b = good;
    b[8] = uint8_t(kMaxAvatars + 1);
    refused(b, "too many avatars");
    // First entry: avatar index u32 at 9, name length at 13.
    b = good;
    b[13] = 33;
    refused(b, "avatar name too long");
    const size_t flags_at = 14 + r.entries[0].name.view().size() + 4;
    b = good;
    b[flags_at] = 0x80;
    refused(b, "unknown avatar flags");
    const size_t offsets_at = flags_at + 1 + 4;
    b = good;
    wire::put_f32(b.data() + offsets_at + 8, std::nanf(""));
    refused(b, "bone offset not finite or out of range");
    b = good;
    wire::put_f32(b.data() + offsets_at, 1e30f);
    refused(b, "bone offset not finite or out of range");
    b = good;
    const size_t second_at = offsets_at + size_t(kBoneCount - 1) * 12;
    std::copy(b.begin() + 9, b.begin() + 13, b.begin() + long(second_at));
    refused(b, "avatar listed twice");
    std::vector<uint8_t> huge(kMaxRosterBytes + 1, 0);
    refused(huge, "roster too large");
}
