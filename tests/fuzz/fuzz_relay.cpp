// libFuzzer target: the relay decoders (roster, pose packet, and the viewer's inbox, which splits a
// datagram of pose packets) on arbitrary bytes. The first byte picks the peer the packet seems to
// come from.
#include "core/relay/pose_packet.h"
#include "core/relay/relay_inbox.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>

using namespace axis;
using namespace axis::relay;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static std::unique_ptr<Roster> roster = std::make_unique<Roster>();
    static std::unique_ptr<BvhFrame> frame = std::make_unique<BvhFrame>();
    static std::unique_ptr<RelayInbox> inbox;
    if (!inbox) {
        inbox = std::make_unique<RelayInbox>();
        inbox->reset(1, 8);
    }
    if (size == 0) {
        return 0;
    }
    const int64_t sender = data[0] & 1 ? 1 : int64_t(data[0]);
    ++data;
    --size;
    if (decode_roster(data, size, *roster)) {
        if (roster->count > kMaxAvatars) {
            std::abort();
        }
    }
    RosterEntry entry;
    entry.with_disp = size & 1;
    entry.with_ref = size & 2;
    if (decode_pose_packet(data, size, entry, RotationOrder(size % 6), *frame)) {
        for (int i = 0; i < frame->data_count; ++i) {
            if (!std::isfinite(frame->values[size_t(i)])) {
                std::abort(); // a crafted pose packet never yields NaN
            }
        }
    }
    inbox->push(sender, data, size);
    while (inbox->next(RotationOrder::YXZ, *frame)) {
    }
    return 0;
}
