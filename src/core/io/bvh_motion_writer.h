// Writes a BVH file as its frames come (exports of takes of any length): the hierarchy first,
// then each motion row appended, and the frame count and frame time patched in at the end. Its
// memory is one row plus a 64 KiB buffer, whatever the take's length. The text is the same as
// write_bvh's (bvh_file.h serves both), except that the two header numbers are padded with
// spaces to a fixed width so that they can be written last.
#pragma once

#include "bvh_file.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace axis {

// Where the writer puts its bytes: appended, plus one overwrite of bytes already written.
class BvhOutput {
  public:
    virtual ~BvhOutput() = default;
    virtual bool write(const char* data, size_t size) = 0;
    virtual bool overwrite(uint64_t offset, const char* data, size_t size) = 0;
};

// A file on disk. open() refuses what cannot be patched afterwards (a pipe, a terminal).
class BvhFileOutput : public BvhOutput {
  public:
    ~BvhFileOutput() override;
    bool open(const std::string& path, std::string* error = nullptr);
    bool write(const char* data, size_t size) override;
    bool overwrite(uint64_t offset, const char* data, size_t size) override;
    // False, with the reason in `error`, when any write, the patch or the close failed.
    bool close(std::string* error = nullptr);
    const std::string& path() const { return path_; }

  private:
    bool fail(const char* what);

    std::FILE* file_ = nullptr;
    std::string path_, error_;
    bool failed_ = false;
};

// In memory (TakeRecorder::to_bvh, tests).
class BvhStringOutput : public BvhOutput {
  public:
    bool write(const char* data, size_t size) override;
    bool overwrite(uint64_t offset, const char* data, size_t size) override;
    std::string text;
};

class BvhMotionWriter {
  public:
    // Writes the hierarchy of `file` (its joints; its motion is ignored) and the MOTION header.
    bool begin(BvhOutput& out, const BvhFile& file);
    // One frame: channel_count() values in `file`'s channel order.
    bool add_row(const float* row);
    // Writes what is buffered and patches in the frame count and `frame_time`.
    bool finish(double frame_time);
    uint64_t frames() const { return frames_; }
    int channel_count() const { return channels_; }

  private:
    bool flush();

    BvhOutput* out_ = nullptr;
    std::vector<int> columns_;
    std::string buffer_;
    uint64_t written_ = 0, frames_at_ = 0, time_at_ = 0, frames_ = 0;
    int channels_ = 0;
    bool ok_ = false;
};

} // namespace axis
