// How many avatars (performers) one stream may carry through this plugin: the receiver's slots
// (ReceiverConfig::max_avatars is 1..kMaxAvatars, a slot is about 40 KB allocated at start()) and
// the relay's roster (pose packets carry the slot in a u8). Here, below both, so the receiver and
// the relay read one bound instead of two kept equal by hand.
#pragma once

namespace axis {

constexpr int kMaxAvatars = 64;

} // namespace axis
