// Source poses decoded on the receive thread: what a consumer asks for (the skeleton, by revision)
// and what it gets back. Decoding there moves Euler -> quaternion and FK, a few µs per frame, off
// the consumer's thread (in Godot, the main thread), once per stream frame.
#pragma once

#include "core/net/frame_info.h"
#include "core/protocol/bvh_frame.h"
#include "core/retarget/source_pose.h"
#include "core/retarget/source_skeleton.h"

#include <cstdint>
#include <optional>

namespace axis {

// The skeleton the writer thread decodes BVH frames onto (Euler -> quaternions -> FK), named by a
// revision its owner bumps on every change; revision 0 means "do not decode".
struct PoseSkeleton {
    uint64_t revision = 0;
    SourceSkeleton skeleton;
};

// The identity of the newest BVH frame of an avatar, as latest_posed() hands it over (the pose goes
// into a SourcePose of the caller's, so that it is copied once).
struct PosedFrame {
    FrameInfo info;
    uint32_t frame_index = 0;
    std::optional<Timecode> timecode;
};

enum class LatestPosed {
    None,      // no BVH frame of that avatar yet
    Unchanged, // the newest one is the sequence the caller already has: nothing was copied
    Posed,     // a newer one, with the pose the writer thread decoded with the revision asked for
    Raw,       // a newer one decoded with another revision (or none): `raw` holds it to decode
};

} // namespace axis
