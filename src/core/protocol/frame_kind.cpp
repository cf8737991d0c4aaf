#include "frame_kind.h"

namespace axis {

std::string_view to_string(FrameKind kind) {
    switch (kind) {
    case FrameKind::Bvh:
        return "bvh";
    case FrameKind::BvhString:
        return "bvh_string";
    case FrameKind::Calc:
        return "calc";
    case FrameKind::CalcLegacy:
        return "calc_legacy";
    }
    return "unknown";
}

} // namespace axis
