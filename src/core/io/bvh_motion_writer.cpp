#include "bvh_motion_writer.h"

#include <cerrno>
#include <cstring>

namespace axis {

namespace {

constexpr size_t kBufferBytes = 1 << 16;
// Wide enough for any uint64 count and for the shortest round-trip decimal of any double.
constexpr size_t kFramesWidth = 20, kFrameTimeWidth = 24;

std::string padded(std::string s, size_t width) {
    if (s.size() < width) {
        s.append(width - s.size(), ' ');
    }
    return s;
}

} // namespace

BvhFileOutput::~BvhFileOutput() {
    close();
}

bool BvhFileOutput::fail(const char* what) {
    if (!failed_) {
        error_ = std::string("cannot ") + what + " " + path_ + ": " + std::strerror(errno);
    }
    failed_ = true;
    return false;
}

bool BvhFileOutput::open(const std::string& path, std::string* error) {
    close();
    path_ = path;
    error_.clear();
    failed_ = false;
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_) {
        fail("create");
    } else if (std::fseek(file_, 0, SEEK_SET) != 0) {
        // The frame count is patched in at the end, which a pipe cannot take.
        fail("seek in (not a regular file?)");
    }
    if (failed_ && error) {
        *error = error_;
    }
    return !failed_;
}

bool BvhFileOutput::write(const char* data, size_t size) {
    if (!file_ || failed_) {
        return false;
    }
    return std::fwrite(data, 1, size, file_) == size || fail("write");
}

bool BvhFileOutput::overwrite(uint64_t offset, const char* data, size_t size) {
    if (!file_ || failed_) {
        return false;
    }
    if (std::fflush(file_) != 0 || std::fseek(file_, long(offset), SEEK_SET) != 0) {
        return fail("seek in");
    }
    if (std::fwrite(data, 1, size, file_) != size) {
        return fail("write");
    }
    return std::fseek(file_, 0, SEEK_END) == 0 || fail("seek in");
}

bool BvhFileOutput::close(std::string* error) {
    if (file_) {
        if (std::fclose(file_) != 0) {
            fail("write");
        }
        file_ = nullptr;
    }
    if (failed_ && error) {
        *error = error_;
    }
    return !failed_;
}

bool BvhStringOutput::write(const char* data, size_t size) {
    text.append(data, size);
    return true;
}

bool BvhStringOutput::overwrite(uint64_t offset, const char* data, size_t size) {
    if (offset + size > text.size()) {
        return false;
    }
    text.replace(size_t(offset), size, data, size);
    return true;
}

bool BvhMotionWriter::begin(BvhOutput& out, const BvhFile& file) {
    out_ = &out;
    frames_ = 0;
    channels_ = file.channel_count();
    buffer_.clear();
    buffer_.reserve(kBufferBytes + 64 * size_t(channels_) + 64);
    columns_ = append_bvh_hierarchy(buffer_, file);
    buffer_ += "Frames: ";
    frames_at_ = buffer_.size();
    buffer_ += padded("0", kFramesWidth) + "\nFrame Time: ";
    time_at_ = buffer_.size();
    buffer_ += padded("0", kFrameTimeWidth) + "\n";
    written_ = 0;
    ok_ = true;
    return flush();
}

bool BvhMotionWriter::flush() {
    ok_ = ok_ && out_->write(buffer_.data(), buffer_.size());
    written_ += buffer_.size();
    buffer_.clear();
    return ok_;
}

bool BvhMotionWriter::add_row(const float* row) {
    if (!ok_) {
        return false;
    }
    append_bvh_row(buffer_, row, columns_);
    ++frames_;
    return buffer_.size() < kBufferBytes || flush();
}

bool BvhMotionWriter::finish(double frame_time) {
    if (!ok_ || !flush()) {
        return false;
    }
    std::string time_text;
    append_bvh_frame_time(time_text, frame_time);
    const std::string frames_text = padded(std::to_string(frames_), kFramesWidth);
    time_text = padded(time_text, kFrameTimeWidth);
    ok_ = out_->overwrite(frames_at_, frames_text.data(), frames_text.size()) &&
          out_->overwrite(time_at_, time_text.data(), time_text.size());
    return ok_;
}

} // namespace axis
