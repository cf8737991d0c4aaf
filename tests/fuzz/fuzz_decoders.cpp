// libFuzzer target: each decoder on arbitrary bytes of arbitrary length (not only framed ones),
// and the per-bone accessors of whatever decodes.
#include "core/protocol/decoder.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace axis;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static auto bvh = std::make_unique<BvhFrame>();
    static auto calc = std::make_unique<CalcFrame>();
    static auto legacy = std::make_unique<LegacyCalcFrame>();
    std::vector<uint8_t> copy(data, data + size);
    std::string error;
    if (decode_bvh(copy.data(), copy.size(), *bvh, &error) ||
        decode_bvh_string(copy.data(), copy.size(), *bvh, &error)) {
        float sink = 0;
        for (int j = -1; j <= bvh->joint_count(); ++j) {
            glm::quat q = bvh->rotation(j);
            sink += q.w + bvh->position(j).x + float(bvh->has_position(j));
        }
        sink += bvh->reference_position().x + bvh->reference_euler().y;
        const int last = bvh->joint_count() - 1;
        if (last >= 0 && bvh->value_offset(last) + (bvh->has_position(last) ? 6 : 3) > int(bvh->data_count)) {
            __builtin_trap(); // an accessor would read past the decoded values
        }
        volatile float keep = sink;
        (void)keep;
    }
    decode_calc(copy.data(), copy.size(), *calc, &error);
    decode_calc_legacy(copy.data(), copy.size(), *legacy, &error);
    return 0;
}
