#include "framer.h"

#include "bvh_frame.h"
#include "bvh_string_scanner.h"
#include "byte_io.h"
#include "remote_scan.h"
#include "version.h"

#include <cstring>

namespace axis {

namespace {

struct CandidateTable {
    bool start[256] = {};
    constexpr CandidateTable() {
        for (int c = 0; c < 256; ++c) {
            start[c] = is_binary_token_start(uint8_t(c)) || (c >= '0' && c <= '9');
        }
    }
};
constexpr CandidateTable kCandidates;

// A byte that may begin a frame or packet; garbage runs stop at these.
constexpr bool is_candidate_start(uint8_t c) {
    return kCandidates.start[c];
}

// Whether `second` may follow `first` in anything scan() would accept: the token pairs, and an
// index digit followed by a digit or the space or tab that ends the index.
constexpr bool can_follow(uint8_t first, uint8_t second) {
    auto second_of = [second](uint16_t token) { return second == uint8_t(token >> 8); };
    switch (first) {
    case uint8_t(kBvhToken1 & 0xFF): // also Legacy Calc and command tokens
        return second_of(kBvhToken1) || second_of(kLegacyCalcToken1) || second_of(kCommandToken1);
    case uint8_t(kCalcToken1 & 0xFF):
        return second_of(kCalcToken1);
    case uint8_t(kRemoteToken1 & 0xFF):
        return second_of(kRemoteToken1);
    default:
        return (second >= '0' && second <= '9') || second == ' ' || second == '\t';
    }
}

struct PairTable {
    uint64_t bits[1024] = {};
    constexpr PairTable() {
        for (int a = 0; a < 256; ++a) {
            if (!is_candidate_start(uint8_t(a))) {
                continue;
            }
            for (int b = 0; b < 256; ++b) {
                if (can_follow(uint8_t(a), uint8_t(b))) {
                    const int k = a << 8 | b;
                    bits[k >> 6] |= uint64_t(1) << (k & 63);
                }
            }
        }
    }
    bool viable(uint8_t a, uint8_t b) const {
        const int k = a << 8 | b;
        return (bits[k >> 6] >> (k & 63)) & 1;
    }
};
constexpr PairTable kPairs;

// A command payload holding the start of a binary frame is taken for garbage: the frame is
// then found by resynchronising instead of being skipped with the payload.
bool holds_frame_token(const uint8_t* p, size_t n) {
    for (size_t i = 0; i + 1 < n; ++i) {
        if (is_binary_token_start(p[i])) {
            const uint16_t t = wire::u16(p + i);
            if (t == kBvhToken1 || t == kCalcToken1 || t == kLegacyCalcToken1 || t == kCommandToken1 ||
                t == kRemoteToken1) {
                return true;
            }
        }
    }
    return false;
}

bool is_filler(uint8_t c) {
    return c == '\r' || c == '\n' || c == ' ' || c == '\t' || c == 0;
}

} // namespace

Framer::Framer() : Framer(false) {}

Framer::Framer(bool exhaustive) : exhaustive_(exhaustive) {
    buf_.resize(kMaxBuffer);
}

void Framer::reset() {
    begin_ = end_ = 0;
    in_ = nullptr;
    in_size_ = in_pos_ = 0;
    pos_ = 0;
    resyncing_ = false;
    after_string_ = false;
    string_scan_ = StringScanState{};
    string_floor_ = 0;
}

void Framer::feed(const uint8_t* data, size_t size) {
    if (in_pos_ < in_size_) {
        top_up();
        if (in_pos_ < in_size_) {
            // The caller fed again without draining and the buffer is full: the rest of the old
            // chunk is lost, and the stream resynchronises on the new one.
            size_t lost = in_size_ - in_pos_;
            stats_.bytes_skipped += lost;
            ++stats_.resyncs;
            resyncing_ = true;
        }
    }
    stats_.bytes += size;
    in_ = data;
    in_size_ = data ? size : 0;
    in_pos_ = 0;
}

void Framer::top_up() {
    size_t want = in_size_ - in_pos_;
    if (want == 0) {
        return;
    }
    if (kMaxBuffer - end_ < want && begin_ > 0) {
        std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
        end_ -= begin_;
        begin_ = 0;
    }
    size_t n = kMaxBuffer - end_ < want ? kMaxBuffer - end_ : want;
    std::memcpy(buf_.data() + end_, in_ + in_pos_, n);
    end_ += n;
    in_pos_ += n;
}

void Framer::consume(size_t n, bool from_buffer) {
    if (string_scan_.at != 0) {
        string_scan_ = StringScanState{}; // the stream position moves on: a new candidate
    }
    pos_ += n;
    if (from_buffer) {
        begin_ += n;
        if (begin_ == end_) {
            begin_ = end_ = 0;
        }
    } else {
        in_pos_ += n;
    }
}

Framer::Step Framer::scan(const uint8_t* p, size_t n) {
    const Step need_more{Scan::NeedMore, 0, FrameKind::Bvh};
    const Step garbage1{Scan::Garbage, 1, FrameKind::Bvh};
    const uint8_t b0 = p[0];
    if (b0 == 0xDF) {
        // Remote-control message (protocol.md section 14): accepted only whole and well formed,
        // and not when it holds the start of a frame (that frame is then found by resyncing).
        const RemoteScanResult r = scan_remote_message(p, n);
        if (r.status == RemoteScan::Message &&
            !holds_frame_token(p + kRemoteHeaderSize, r.size - kRemoteHeaderSize - kRemoteTrailerSize)) {
            return {Scan::Remote, r.size, FrameKind::Bvh};
        }
        return r.status == RemoteScan::NeedMore ? need_more : garbage1;
    }
    if (b0 == 0xFF || b0 == 0xCF) {
        if (n < 2) {
            return need_more;
        }
        const uint16_t token = wire::u16(p);
        if (token == kCommandToken1) {
            // Newer CommandPackHeader: token, type, id, nDataBytes u32, reserved u32, 0xBBFF@14.
            if (n < 16) {
                return need_more;
            }
            if (wire::u16(p + 14) == kCommandToken2) {
                const uint32_t data_bytes = wire::u32(p + 6);
                if (data_bytes > kMaxCommandDataBytes) {
                    return garbage1;
                }
                const size_t size = 16 + size_t(data_bytes);
                if (n < size) {
                    return need_more;
                }
                if (holds_frame_token(p + 16, data_bytes)) {
                    return garbage1;
                }
                return {Scan::Command, size, FrameKind::Bvh};
            }
            // MocapApi tracker package: 0xBBFF at 32; its length is not known, so only the header
            // is skipped and whatever follows is resynchronised on.
            if (n < 34) {
                return need_more;
            }
            if (wire::u16(p + 32) == kCommandToken2) {
                return {Scan::Command, 34, FrameKind::Bvh};
            }
            // Old 64-byte CommandPack with 0xBBFF at 62.
            if (n < kHeaderSize) {
                return need_more;
            }
            if (wire::u16(p + 62) == kCommandToken2) {
                return {Scan::Command, kHeaderSize, FrameKind::Bvh};
            }
            return garbage1;
        }
        FrameKind kind;
        uint16_t token2;
        if (token == kBvhToken1) {
            kind = FrameKind::Bvh;
            token2 = kBvhToken2;
        } else if (token == kCalcToken1) {
            kind = FrameKind::Calc;
            token2 = kCalcToken2;
        } else if (token == kLegacyCalcToken1) {
            kind = FrameKind::CalcLegacy;
            token2 = kLegacyCalcToken2;
        } else {
            return garbage1;
        }
        if (n < kHeaderSize) {
            return need_more;
        }
        if (wire::u16(p + 62) != token2) {
            return garbage1;
        }
        size_t size = 0;
        if (kind == FrameKind::Calc) {
            uint32_t data_bytes = wire::u32(p + 6);
            if (data_bytes > kMaxCalcDataBytes) {
                return garbage1;
            }
            size = kHeaderSize + data_bytes;
        } else if (kind == FrameKind::CalcLegacy) {
            uint32_t count = wire::u32(p + 6);
            if (count > kMaxLegacyCalcFloats) {
                return garbage1;
            }
            size = kHeaderSize + 4 * size_t(count);
        } else {
            const Version version = Version::from_wire(p + 2);
            if (version.major > 2) {
                return garbage1; // MocapApi rejects these too
            }
            const uint32_t count = version < kVersionAxisNeuron ? wire::u32(p + 6) : wire::u16(p + 6);
            if (count == 0 || count > uint32_t(kMaxBvhValues)) {
                return garbage1;
            }
            size = kHeaderSize + 4 * size_t(count);
            if (version >= kVersionGenC) {
                // Trailing sections: each count is read before its records can be sized.
                if (n < size + 4) {
                    return need_more;
                }
                uint32_t rigid = wire::u32(p + size);
                if (rigid > kMaxGenCRigidBodies) {
                    return garbage1;
                }
                size += 4 + 44 * size_t(rigid);
                if (version >= kVersionGenCGrounding && (p[61] & 0x40)) {
                    if (n < size + 4) {
                        return need_more;
                    }
                    uint32_t points = wire::u32(p + size);
                    if (points > kMaxGenCGroundablePoints) {
                        return garbage1;
                    }
                    size += 4 + 128 * size_t(points);
                    if (n < size + 4) {
                        return need_more;
                    }
                    uint32_t bones = wire::u32(p + size);
                    if (bones > kMaxGenCGroundingBones) {
                        return garbage1;
                    }
                    size += 4 + 4 * size_t(bones);
                }
                // A damaged count that still fits would swallow the frame after it: a frame
                // header inside the sections ends this frame there (it then decodes without them).
                const size_t sections = kHeaderSize + 4 * size_t(count);
                if (n < size) {
                    return need_more;
                }
                for (size_t q = sections; q + 1 < size; ++q) {
                    if (p[q] == 0xFF && p[q + 1] == 0xDD) {
                        if (n < q + kHeaderSize) {
                            return need_more; // decide once the whole candidate header is here
                        }
                        if (wire::u16(p + q + 62) == kBvhToken2) {
                            return {Scan::Frame, q, kind};
                        }
                    }
                }
            }
        }
        if (n < size) {
            return need_more;
        }
        return {Scan::Frame, size, kind};
    }
    if (b0 >= '0' && b0 <= '9') {
        if (pos_ < string_floor_) {
            return garbage1; // inside a rejected string frame: its tail is no frame
        }
        StringScanResult r = scan_bvh_string(p, n, string_scan_);
        if (r.status == StringScan::Frame) {
            return {Scan::Frame, r.size, FrameKind::BvhString};
        }
        if (r.status == StringScan::NeedMore) {
            return need_more;
        }
        if (r.poisoned > 0 && pos_ + r.poisoned > string_floor_) {
            string_floor_ = pos_ + r.poisoned;
        }
        return {Scan::Garbage, exhaustive_ ? 1 : r.size, FrameKind::Bvh};
    }
    size_t run = 1;
    if (after_string_ && is_filler(b0)) {
        while (run < n && is_filler(p[run])) {
            ++run;
        }
        return {Scan::Filler, run, FrameKind::Bvh};
    }
    while (run < n && !is_candidate_start(p[run])) {
        ++run;
    }
    return {Scan::Garbage, run, FrameKind::Bvh};
}

bool Framer::next(RawFrame& out) {
    for (;;) {
        const bool from_buffer = end_ > begin_;
        const uint8_t* p = from_buffer ? buf_.data() + begin_ : in_ + in_pos_;
        const size_t n = from_buffer ? end_ - begin_ : in_size_ - in_pos_;
        if (n == 0) {
            return false;
        }
        Step step = scan(p, n);
        if (step.scan == Scan::NeedMore && from_buffer && in_pos_ < in_size_ && n < kMaxBuffer) {
            // Only a candidate that needs them pulls more input into the buffer: topping up
            // before every step would compact the buffer once per candidate.
            top_up();
            continue;
        }
        if (step.scan == Scan::NeedMore && from_buffer && n == kMaxBuffer) {
            step = {Scan::Garbage, 1, FrameKind::Bvh}; // cannot happen within the limits above
        }
        switch (step.scan) {
        case Scan::Frame:
            out = {step.kind, p, step.size};
            consume(step.size, from_buffer);
            ++stats_.frames;
            resyncing_ = false;
            after_string_ = step.kind == FrameKind::BvhString;
            return true;
        case Scan::Command:
            ++stats_.command_packets;
            resyncing_ = false;
            after_string_ = false;
            consume(step.size, from_buffer);
            break;
        case Scan::Remote:
            ++stats_.remote_messages;
            resyncing_ = false;
            after_string_ = false;
            if (remote_sink_) {
                remote_sink_(remote_context_, p, step.size);
            }
            consume(step.size, from_buffer);
            break;
        case Scan::Filler:
            consume(step.size, from_buffer);
            break;
        case Scan::Garbage:
            if (!resyncing_) {
                ++stats_.resyncs;
                resyncing_ = true;
            }
            after_string_ = false;
            // The garbage run goes on to the next byte that may start something (one step per
            // candidate, which is what hostile input is made of).
            // A candidate whose second byte already rules it out is garbage too (the verdict
            // scan() would give, without a step of its own): one table bit per byte pair keeps
            // this loop free of unpredictable branches on hostile input.
            while (step.size + 1 < n && !kPairs.viable(p[step.size], p[step.size + 1])) {
                ++step.size;
            }
            if (step.size + 1 == n && !is_candidate_start(p[step.size])) {
                ++step.size;
            }
            stats_.bytes_skipped += step.size;
            consume(step.size, from_buffer);
            break;
        case Scan::NeedMore:
            if (!from_buffer) {
                // Keep the incomplete frame; the caller's chunk may go away after this call.
                top_up();
            }
            return false;
        }
    }
}

} // namespace axis
