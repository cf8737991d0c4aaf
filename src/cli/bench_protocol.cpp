// Protocol benchmarks (group "protocol"): framing + decoding against a memcpy of the same bytes.
#include "bench.h"
#include "bench_sample_frame.h"

#include "core/protocol/adversarial_input.h"
#include "core/protocol/bone_table.h"
#include "core/protocol/decoder.h"
#include "core/protocol/encoder.h"
#include "core/protocol/framer.h"

#include <cstring>
#include <memory>

namespace axis::cli {

namespace {

double memcpy_ns(size_t bytes, double seconds) {
    std::vector<uint8_t> src(bytes, 0x5A), dst(bytes);
    return measure_ns(
        [&] {
            std::memcpy(dst.data(), src.data(), bytes);
            do_not_optimize(dst.data());
        },
        0, seconds);
}

void run(std::vector<BenchResult>& out, bool quick) {
    const double seconds = quick ? 0.01 : 0.05;
    auto framer = std::make_unique<Framer>();
    auto frame = std::make_unique<AnyFrame>();
    RawFrame raw;

    std::vector<uint8_t> bvh;
    encode_bvh(sample_bvh_frame(), bvh);
    const double memcpy_bvh = memcpy_ns(bvh.size(), seconds);
    {
        double ns = measure_ns(
            [&] {
                framer->feed(bvh.data(), bvh.size());
                while (framer->next(raw)) {
                    decode(raw, *frame);
                }
                do_not_optimize(frame->bvh.values[0]);
            },
            0, seconds);
        out.push_back(
            {"protocol.framer_decode_bvh_1480B", ns, "memcpy_1480B", memcpy_bvh, "\"target_ratio\":3"});
    }
    {
        glm::quat quats[kBoneCount];
        double ns = measure_ns(
            [&] {
                framer->feed(bvh.data(), bvh.size());
                while (framer->next(raw)) {
                    decode(raw, *frame);
                }
                frame->bvh.rotations(quats, kBoneCount);
                do_not_optimize(quats[kBoneCount - 1].w);
            },
            0, seconds);
        out.push_back(
            {"protocol.bvh_frame_to_59_quats", ns, "memcpy_1480B", memcpy_bvh, "\"target_ns\":5000"});
    }
    {
        std::vector<uint8_t> text;
        encode_bvh_string(sample_bvh_frame(), text);
        double ns = measure_ns(
            [&] {
                framer->feed(text.data(), text.size());
                while (framer->next(raw)) {
                    decode(raw, *frame);
                }
                do_not_optimize(frame->bvh.values[0]);
            },
            0, seconds);
        char label[48];
        std::snprintf(label, sizeof label, "memcpy_%zuB", text.size());
        out.push_back({"protocol.framer_decode_bvh_string", ns, label, memcpy_ns(text.size(), seconds), ""});
    }
    {
        CalcFrame c;
        c.version = Version{2, 0, 0, 0};
        c.category = 1;
        c.mask = 0xFE;
        c.body_count = kBoneCount;
        std::vector<uint8_t> calc;
        encode_calc(c, calc);
        double ns = measure_ns(
            [&] {
                framer->feed(calc.data(), calc.size());
                while (framer->next(raw)) {
                    decode(raw, *frame);
                }
                do_not_optimize(frame->calc.parts[0].bone_quat.w);
            },
            0, seconds);
        char label[48];
        std::snprintf(label, sizeof label, "memcpy_%zuB", calc.size());
        out.push_back({"protocol.framer_decode_calc_5020B", ns, label, memcpy_ns(calc.size(), seconds), ""});
    }
    {
        // Worst-case chunking: the same BVH frame fed one TCP-sized piece at a time (256 bytes).
        double ns = measure_ns(
            [&] {
                for (size_t at = 0; at < bvh.size(); at += 256) {
                    framer->feed(bvh.data() + at, std::min<size_t>(256, bvh.size() - at));
                    while (framer->next(raw)) {
                        decode(raw, *frame);
                    }
                }
                do_not_optimize(frame->bvh.values[0]);
            },
            0, seconds);
        out.push_back({"protocol.framer_decode_bvh_in_256B_chunks", ns, "memcpy_1480B", memcpy_bvh, ""});
    }
    {
        // Hostile streams against random bytes, fed as the receiver reads them (64 KiB at a time).
        // The scan must stay linear: target at least 0.3x the throughput on random bytes.
        const size_t size = quick ? (size_t(1) << 18) : (size_t(1) << 20);
        std::vector<uint8_t> bytes;
        auto scan_ns = [&](AdversarialInput kind) {
            make_adversarial_input(kind, size, 7, bytes);
            return measure_ns(
                [&] {
                    framer->reset();
                    for (size_t at = 0; at < bytes.size(); at += 65536) {
                        framer->feed(bytes.data() + at, std::min<size_t>(65536, bytes.size() - at));
                        while (framer->next(raw)) {
                            do_not_optimize(raw.size);
                        }
                    }
                },
                1, seconds);
        };
        char baseline[64];
        std::snprintf(baseline, sizeof baseline, "framer_scan_random_bytes_%zuKiB", size >> 10);
        for (AdversarialInput kind : kAdversarialInputs) {
            // The baseline right before and after, the faster taken: a busy machine slows
            // a run, never speeds it up.
            const double before = scan_ns(AdversarialInput::RandomBytes);
            const double ns = scan_ns(kind);
            const double after = scan_ns(AdversarialInput::RandomBytes);
            const double random_ns = before < after ? before : after;
            char extra[96];
            std::snprintf(extra, sizeof extra, "\"throughput_ratio\":%.3f,\"target_throughput_ratio\":0.3",
                          ns > 0 ? random_ns / ns : 0.0);
            out.push_back(
                {"protocol.framer_scan_" + std::string(to_string(kind)), ns, baseline, random_ns, extra});
        }
    }
}

} // namespace

AXIS_BENCH(protocol, "protocol", run);

} // namespace axis::cli
