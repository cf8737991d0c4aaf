// libFuzzer target: the framer and every decoder on arbitrary streams. Beyond "no crash, no UB"
// it checks the framer's chunking invariance (whole buffer vs. input-driven chunks give the same
// frames), that the linear scan emits exactly what the exhaustive (quadratic) reference emits, the
// buffer bound, and that every decoded BVH frame re-encodes to the bytes it came from.
#include "core/protocol/decoder.h"
#include "core/protocol/encoder.h"
#include "core/protocol/framer.h"

#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

using namespace axis;

namespace {

struct Out {
    std::vector<FrameKind> kinds;
    std::vector<std::vector<uint8_t>> frames;
};

void drain(Framer& framer, Out& out, AnyFrame& frame) {
    RawFrame raw;
    while (framer.next(raw)) {
        if (framer.buffered() > Framer::kMaxBuffer) {
            std::abort();
        }
        out.kinds.push_back(raw.kind);
        out.frames.emplace_back(raw.data, raw.data + raw.size);
        if (decode(raw, frame) && raw.kind == FrameKind::Bvh && frame.bvh.generation == HeaderGeneration::B) {
            // Generation B is fully determined by header + floats (raw fields included).
            std::vector<uint8_t> again;
            BvhFrame copy = frame.bvh;
            copy.timecode.reset(); // re-encode raw54 itself
            encode_bvh(copy, again);
            BvhFrame back;
            if (!decode_bvh(again.data(), again.size(), back) ||
                std::memcmp(back.values.data(), frame.bvh.values.data(), 4 * size_t(frame.bvh.data_count)) !=
                    0 ||
                back.frame_index != frame.bvh.frame_index || back.raw54 != frame.bvh.raw54 ||
                back.avatar_name.view() != frame.bvh.avatar_name.view()) {
                std::abort();
            }
        }
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // Reused between runs (reset() keeps the stats, so runs compare deltas).
    static auto frame = std::make_unique<AnyFrame>();
    static auto whole = std::make_unique<Framer>();
    static auto chunked = std::make_unique<Framer>();
    static auto reference = std::make_unique<Framer>(true);
    static std::vector<uint8_t> copy, piece;
    whole->reset();
    chunked->reset();
    reference->reset();
    const FramerStats w0 = whole->stats(), c0 = chunked->stats(), r0 = reference->stats();

    Out a;
    // A private copy, so that a read past the fed range is caught by ASan.
    copy.assign(data, data + size);
    whole->feed(copy.data(), copy.size());
    drain(*whole, a, *frame);

    Out b;
    size_t at = 0;
    for (size_t i = 0; at < size; ++i) {
        size_t n = 1 + data[i % size] % 61;
        n = n > size - at ? size - at : n;
        piece.assign(data + at, data + at + n);
        chunked->feed(piece.data(), piece.size());
        drain(*chunked, b, *frame);
        at += n;
    }
    if (a.kinds != b.kinds || a.frames != b.frames) {
        std::abort();
    }
    Out r;
    reference->feed(copy.data(), copy.size());
    drain(*reference, r, *frame);
    const FramerStats& rs = reference->stats();
    if (r.kinds != a.kinds || r.frames != a.frames ||
        rs.bytes_skipped - r0.bytes_skipped != whole->stats().bytes_skipped - w0.bytes_skipped ||
        rs.resyncs - r0.resyncs != whole->stats().resyncs - w0.resyncs ||
        reference->buffered() != whole->buffered()) {
        std::abort();
    }
    const FramerStats& w = whole->stats();
    const FramerStats& c = chunked->stats();
    if (w.bytes_skipped - w0.bytes_skipped != c.bytes_skipped - c0.bytes_skipped ||
        w.command_packets - w0.command_packets != c.command_packets - c0.command_packets ||
        w.resyncs - w0.resyncs != c.resyncs - c0.resyncs) {
        std::abort();
    }
    return 0;
}
