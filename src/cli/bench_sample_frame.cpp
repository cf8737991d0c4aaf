#include "bench_sample_frame.h"

#include "core/protocol/bone_table.h"

namespace axis::cli {

BvhFrame sample_bvh_frame() {
    BvhFrame f;
    f.version = kVersionAxisStudio;
    f.with_disp = true;
    f.avatar_name.assign("chr00");
    const BvhLayout layout = f.layout();
    f.data_count = uint16_t(layout.value_count(kBoneCount));
    const BoneTable& t = bone_table(SkeletonKind::AxisStudio);
    for (int j = 0; j < kBoneCount; ++j) {
        for (int k = 0; k < 3; ++k) {
            f.values[size_t(layout.offset(j) + k)] = t.rest_offsets[size_t(j)][k];
            f.values[size_t(layout.rotation_offset(j) + k)] = float((j * 7 + k * 13) % 90) - 45.0f;
        }
    }
    return f;
}

} // namespace axis::cli
