// The BVH frame the protocol and retarget benchmarks share: Axis Studio's usual 354-value layout
// (displacement, no reference), joints at their rest offsets with varied rotations.
#pragma once

#include "core/protocol/bvh_frame.h"

namespace axis::cli {

BvhFrame sample_bvh_frame();

} // namespace axis::cli
