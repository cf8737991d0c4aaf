#include "capture_source.h"

#include "core/io/input_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace axis {

CaptureSource::CaptureSource() = default;

CaptureSource::~CaptureSource() {
    close();
}

void CaptureSource::close() {
    reader_.close();
    if (raw_ && raw_owned_) {
        std::fclose(raw_);
    }
    raw_ = nullptr;
    raw_owned_ = false;
}

bool CaptureSource::open(const std::string& path, std::string* error, CaptureInput input) {
    close();
    const bool is_stdin = path == "-" && input == CaptureInput::Any;
    std::FILE* f = nullptr;
    if (input == CaptureInput::RegularFile) {
        f = open_input_file(path, UINT64_MAX, error); // no size bound: it is streamed
        if (!f) {
            return false;
        }
    } else if (!(f = is_stdin ? stdin : std::fopen(path.c_str(), "rb"))) {
        if (error) {
            *error = "cannot open '" + path + "': " + std::strerror(errno);
        }
        return false;
    }
    // Sniff the format from the first bytes, then hand them on: nothing is read twice, so
    // pipes, FIFOs and stdin work like files.
    uint8_t head[sizeof kCaptureMagic] = {};
    size_t n = 0;
    while (n < sizeof head) {
        const size_t got = std::fread(head + n, 1, sizeof head - n, f);
        if (got == 0) {
            break;
        }
        n += got;
    }
    if (std::ferror(f)) {
        if (error) {
            *error = "cannot read '" + path + "': " + std::strerror(errno);
        }
        if (!is_stdin) {
            std::fclose(f);
        }
        return false;
    }
    senders_.clear();
    pending_.clear();
    stats_ = CaptureSourceStats{};
    stats_.passes = 1;
    ended_ = false;
    pass_offset_ns_ = last_time_ns_ = 0;
    pieces_in_pass_ = 0;
    capture_ = axis::is_capture(head, n);
    if (capture_) {
        reader_.set_report_boundaries(true);
        return reader_.open_stream(f, !is_stdin, head, n, path, error);
    }
    sniffed_.assign(head, head + n);
    raw_ = f;
    raw_owned_ = !is_stdin;
    return true;
}

const CaptureSourceStats& CaptureSource::stats() const {
    if (stats_.passes <= 1) {
        stats_.damage = reader_.damage(); // later passes count the same damage again
    }
    return stats_;
}

bool CaptureSource::read_chunk(CaptureChunk& chunk) {
    if (capture_) {
        std::string error;
        const bool ok = reader_.next(chunk, &error);
        if (!ok && !error.empty()) {
            stats_.read_failed = true;
            stats_.error = error;
        }
        return ok;
    }
    if (!raw_) {
        return false;
    }
    chunk.bytes.resize(kRawBlock);
    size_t n = std::min(sniffed_.size(), chunk.bytes.size());
    std::memcpy(chunk.bytes.data(), sniffed_.data(), n);
    sniffed_.clear();
    if (n == 0) {
        n = std::fread(chunk.bytes.data(), 1, chunk.bytes.size(), raw_);
    }
    chunk.bytes.resize(n);
    if (n == 0 && std::ferror(raw_)) {
        stats_.read_failed = true;
        stats_.error = std::strerror(errno);
    }
    chunk.time_ns = 0;
    chunk.source_ipv4 = 0;
    chunk.source_port = 0;
    chunk.boundary = false;
    return n > 0;
}

bool CaptureSource::rewind() {
    if (capture_) {
        return reader_.rewind();
    }
    if (!raw_ || !raw_owned_ || std::fseek(raw_, 0, SEEK_SET) != 0) {
        return false;
    }
    std::clearerr(raw_);
    return true;
}

uint64_t CaptureSource::drop_incomplete(uint64_t& bytes) {
    uint64_t senders = 0;
    for (Pending& p : pending_) {
        if (p.used && !p.bytes.empty()) {
            ++senders;
            bytes += p.bytes.size();
        }
        p.bytes.clear();
        p.used = false;
    }
    senders_.clear();
    return senders;
}

bool CaptureSource::cut(Pending& p, Framer& framer, CapturePiece& piece) {
    const size_t total = p.bytes.size();
    piece.frames.clear();
    RawFrame raw;
    while (framer.next(raw)) {
        // What the framer holds no more is behind it: the frame just returned ends there.
        const size_t end = total - std::min(total, framer.buffered());
        piece.frames.push_back({uint32_t(end - raw.size), uint32_t(raw.size), raw.kind});
    }
    const size_t whole = total - std::min(total, framer.buffered());
    if (whole == 0) {
        return false;
    }
    if (whole == total) {
        piece.bytes.swap(p.bytes);
        p.bytes.clear();
    } else {
        piece.bytes.assign(p.bytes.begin(), p.bytes.begin() + long(whole));
        p.bytes.erase(p.bytes.begin(), p.bytes.begin() + long(whole));
    }
    return true;
}

bool CaptureSource::next(CapturePiece& piece) {
    while (!ended_) {
        if (!read_chunk(chunk_)) {
            // The end of a pass: what is still incomplete never completes.
            uint64_t tail = 0;
            drop_incomplete(tail);
            stats_.tail_bytes = tail;
            if (!playback_.loop || stats_.read_failed || pieces_in_pass_ == 0 || !rewind()) {
                ended_ = true;
                break;
            }
            stats(); // keeps the first pass's damage
            ++stats_.passes;
            pass_offset_ns_ += last_time_ns_ + playback_.loop_gap_ns;
            pass_offset_ns_ = std::min(pass_offset_ns_, kCaptureMaxTimeNs);
            last_time_ns_ = 0;
            pieces_in_pass_ = 0;
            continue;
        }
        if (chunk_.boundary) {
            // Where the live receiver reset its framers: a partial frame must not be spliced
            // onto the next connection's bytes.
            ++stats_.boundaries;
            stats_.cut_frames += drop_incomplete(stats_.cut_bytes);
            continue;
        }
        last_time_ns_ = chunk_.time_ns;
        const size_t slot = senders_.slot_for(chunk_.source_ipv4, chunk_.source_port);
        if (slot >= pending_.size()) {
            pending_.resize(slot + 1);
        }
        Pending& p = pending_[slot];
        if (!p.used || p.ipv4 != chunk_.source_ipv4 || p.port != chunk_.source_port) {
            // A new sender, or one that took an evicted sender's framer (the SenderTable counts
            // the bytes lost).
            p.bytes.clear();
            p.ipv4 = chunk_.source_ipv4;
            p.port = chunk_.source_port;
            p.used = true;
        }
        const size_t before = p.bytes.size();
        p.bytes.insert(p.bytes.end(), chunk_.bytes.begin(), chunk_.bytes.end());
        Framer& framer = senders_.framer(slot);
        framer.feed(p.bytes.data() + before, chunk_.bytes.size());
        if (!cut(p, framer, piece)) {
            continue; // nothing whole yet
        }
        ++pieces_in_pass_;
        piece.time_ns = chunk_.time_ns;
        piece.source_ipv4 = chunk_.source_ipv4;
        piece.source_port = chunk_.source_port;
        const double due = playback_.fast ? 0 : double(pass_offset_ns_ + chunk_.time_ns) / playback_.speed;
        piece.due_ns = int64_t(std::min(due, 1e18)); // about 30 years: no clock arithmetic overflows
        return true;
    }
    return false;
}

std::string damage_summary(const CaptureSourceStats& stats) {
    std::string out;
    if (stats.cut_frames > 0) {
        out += ", " + std::to_string(stats.cut_frames) + " incomplete frame(s) (" +
               std::to_string(stats.cut_bytes) + " bytes) dropped at connection boundaries";
    }
    const CaptureDamage& d = stats.damage;
    if (d.any()) {
        out += ", " + std::to_string(d.chunks) + " damaged chunk(s) (" + std::to_string(d.bytes_skipped) +
               " bytes) skipped" + (d.truncated ? ", the capture ends inside a chunk" : "");
    }
    return out;
}

} // namespace axis
