// Pose datagrams (docs/protocol.md §8.1): the stage's outbox packs every pending pose packet into as
// few datagrams as fit unfragmented, the viewer's inbox splits them and handles each packet as a
// lone one. Crafted datagrams (wrong lengths, truncated, a length past the end, oversized) are
// counted and dropped with bounded work and never cost the valid packets of other datagrams.
#include "core/relay/pose_packet.h"
#include "core/relay/relay_inbox.h"
#include "core/relay/relay_outbox.h"
#include "relay/relay_test_util.h"

#include <doctest/doctest.h>
#include <string>
#include <vector>

using namespace axis;
using namespace axis::relay;
using namespace axis::test;

namespace {

// `frames` stream frames of `avatars` performers, without then with a reference node (the second
// group renumbered after the first), in the order a stage publishes them.
std::vector<BvhFrame> mixed_frames(int avatars, int frames) {
    std::vector<BvhFrame> out;
    for (bool with_ref : {false, true}) {
        SimulatorConfig sc;
        sc.avatar_count = avatars;
        sc.with_ref = with_ref;
        for (BvhFrame f : simulated_frames(sc, size_t(avatars * frames))) {
            if (with_ref) {
                f.avatar_index += uint32_t(avatars);
                f.avatar_name.assign("ref" + std::to_string(f.avatar_index));
            }
            out.push_back(f);
        }
    }
    return out;
}

// The roster the outbox has (taken once) handed to the inbox.
void hand_roster(RelayOutbox& out, RelayInbox& in) {
    std::vector<uint8_t> roster;
    REQUIRE(out.take_roster(roster));
    CHECK_FALSE(in.push(1, roster.data(), roster.size()));
    REQUIRE(in.stats().rosters >= 1);
}

} // namespace

TEST_CASE("relay pose datagram: every pending packet, in order, in as few datagrams as fit") {
    RelayOutbox out;
    out.configure(SkeletonKind::AxisStudio, kDefaultRotationOrder, 120.0f);
    const std::vector<BvhFrame> frames = mixed_frames(8, 3);
    REQUIRE(frames.size() == 48);
    for (const BvhFrame& f : frames) {
        out.publish(f);
    }
    RelayInbox in;
    in.reset(1, 64);
    hand_roster(out, in);
    PoseDatagram d;
    size_t datagrams = 0, packets = 0, bytes = 0;
    while (out.pop_datagram(d)) {
        ++datagrams;
        packets += d.count;
        bytes += d.size;
        CHECK(d.size <= kMaxPoseDatagramBytes);
        CHECK(d.count >= 1);
        CHECK(d.count <= kMaxPosePacketsPerDatagram);
        CHECK(in.push(1, d.bytes.data(), d.size));
    }
    MESSAGE(packets << " pose packets (" << bytes << " B) in " << datagrams << " datagrams of at most "
                    << kMaxPoseDatagramBytes << " B");
    CHECK(packets == frames.size());
    // Four to a datagram, whether 292 B packets or 306 B ones (a reference node): 48 in 12.
    CHECK(kMaxPosePacketsPerDatagram == 4);
    CHECK(datagrams == 12);
    BvhFrame back;
    size_t n = 0;
    while (in.next(kDefaultRotationOrder, back)) {
        REQUIRE(n < frames.size());
        CHECK(back.avatar_index == frames[n].avatar_index);
        CHECK(back.frame_index == frames[n].frame_index);
        CHECK(back.with_ref == frames[n].with_ref);
        double worst = 0;
        for (int b = 0; b < kBoneCount; ++b) {
            worst = std::max(worst, angle_deg(frames[n].rotation(b), back.rotation(b)));
        }
        CHECK(worst <= 0.05);
        ++n;
    }
    CHECK(n == frames.size());
    const InboxStats s = in.stats();
    CHECK(s.poses == frames.size());
    CHECK(s.malformed == 0);
    CHECK(s.packets == datagrams + 1); // and the roster
}

TEST_CASE("relay pose datagram: a packet that did not fit is the first of the next, also for pop()") {
    RelayOutbox out;
    out.configure(SkeletonKind::AxisStudio, kDefaultRotationOrder, 120.0f);
    SimulatorConfig sc;
    sc.avatar_count = 6;
    const std::vector<BvhFrame> frames = simulated_frames(sc, 6);
    for (const BvhFrame& f : frames) {
        out.publish(f);
    }
    PoseDatagram d;
    REQUIRE(out.pop_datagram(d));
    CHECK(d.count == 4);
    CHECK(d.size == 4 * pose_packet_size(kBoneCount, false));
    PosePacket p;
    REQUIRE(out.pop(p)); // the fifth, held back by the datagram
    CHECK(pose_packet_slot(p.bytes.data(), p.size) == 4);
    REQUIRE(out.pop_datagram(d));
    CHECK(d.count == 1);
    CHECK(pose_packet_slot(d.bytes.data(), d.size) == 5);
    CHECK_FALSE(out.pop_datagram(d));
    CHECK(d.count == 0);
    CHECK_FALSE(out.pop(p));
}

TEST_CASE("relay pose datagram: crafted datagrams are counted and dropped, other datagrams are whole") {
    SimulatorConfig sc;
    sc.avatar_count = 3;
    const std::vector<BvhFrame> frames = simulated_frames(sc, 3);
    REQUIRE(frames.size() == 3);
    RelayOutbox out;
    out.configure(SkeletonKind::AxisStudio, kDefaultRotationOrder, 120.0f);
    for (const BvhFrame& f : frames) {
        out.publish(f);
    }
    PoseDatagram good;
    REQUIRE(out.pop_datagram(good));
    REQUIRE(good.count == 3);
    const size_t one = pose_packet_size(kBoneCount, false);

    RelayInbox in;
    in.reset(1, 256);
    hand_roster(out, in);
    BvhFrame back;
    auto decoded = [&] {
        size_t n = 0;
        while (in.next(kDefaultRotationOrder, back)) {
            ++n;
        }
        return n;
    };
    auto push = [&](std::vector<uint8_t> bytes) { return in.push(1, bytes.data(), bytes.size()); };
    const std::vector<uint8_t> valid(good.bytes.begin(), good.bytes.begin() + good.size);

    // Truncated: the last packet is cut short; the two before it are kept.
    CHECK(push(std::vector<uint8_t>(valid.begin(), valid.end() - 5)));
    CHECK(decoded() == 2);
    CHECK(in.stats().malformed == 1);
    // Not a pose packet where the second should start: the first is kept, the rest dropped.
    std::vector<uint8_t> bad_type = valid;
    bad_type[one] = kRosterType;
    CHECK(push(bad_type));
    CHECK(decoded() == 1);
    CHECK(in.stats().malformed == 2);
    // A length past the end: the second claims a reference node (14 bytes more) and the third is
    // then misframed. The first is kept; the second is refused (its roster entry has none).
    std::vector<uint8_t> longer = valid;
    longer[one + 1] |= kSlotWithRef;
    CHECK(push(longer));
    CHECK(decoded() == 1);
    // The misframed third is malformed, or names a slot the roster lacks: counted either way.
    CHECK(in.stats().malformed + in.stats().awaiting_roster == 4);
    const uint64_t after_longer = in.stats().malformed;
    // Trailing bytes too few for a header, and a lone header.
    std::vector<uint8_t> trailing = valid;
    trailing.push_back(kPoseType);
    CHECK(push(trailing));
    CHECK(decoded() == 3);
    CHECK(in.stats().malformed == after_longer + 1);
    // Larger than any stage sends: refused whole, whatever it holds.
    std::vector<uint8_t> huge(kMaxPoseDatagramBytes + 1, kPoseType);
    CHECK_FALSE(push(huge));
    CHECK(in.stats().malformed == after_longer + 2);
    // Every byte a pose type (slot 35, a reference node): at most a datagram's worth of pieces are
    // queued, each refused on decode (no roster entry for that slot).
    const uint64_t awaiting = in.stats().awaiting_roster;
    CHECK(push(std::vector<uint8_t>(kMaxPoseDatagramBytes, kPoseType)));
    CHECK(decoded() == 0);
    const uint64_t pieces = in.stats().awaiting_roster - awaiting;
    CHECK(pieces >= 1);
    CHECK(pieces <= kMaxPoseDatagramBytes / pose_packet_size(kBoneCount, true) + 1);
    CHECK_FALSE(push({}));

    // None of that cost the next valid datagram anything.
    const uint64_t malformed = in.stats().malformed;
    CHECK(push(valid));
    CHECK(decoded() == 3);
    CHECK(in.stats().malformed == malformed);
    CHECK(in.stats().overflows == 0);
}
