// Little-endian bit packing for the pose packet's rotations: values (at most 56 bits each) are
// appended low bit first. The reader never reads past its buffer: it returns zeros and remembers
// that it ran out.
#pragma once

#include <cstddef>
#include <cstdint>

namespace axis::relay {

class BitWriter {
  public:
    explicit BitWriter(uint8_t* out) : out_(out) {}
    void write(uint64_t value, int bits) {
        acc_ |= (value & ((uint64_t(1) << bits) - 1)) << held_;
        held_ += bits;
        while (held_ >= 8) {
            *out_++ = uint8_t(acc_);
            acc_ >>= 8;
            held_ -= 8;
        }
    }
    // Writes the last partial byte (zero padded).
    void flush() {
        if (held_ > 0) {
            *out_++ = uint8_t(acc_);
            acc_ = 0;
            held_ = 0;
        }
    }

  private:
    uint8_t* out_;
    uint64_t acc_ = 0;
    int held_ = 0;
};

class BitReader {
  public:
    BitReader(const uint8_t* data, size_t size) : data_(data), end_(data + size) {}
    uint64_t read(int bits) {
        while (held_ < bits) {
            if (data_ == end_) {
                overrun_ = true;
                return 0;
            }
            acc_ |= uint64_t(*data_++) << held_;
            held_ += 8;
        }
        const uint64_t v = acc_ & ((uint64_t(1) << bits) - 1);
        acc_ >>= bits;
        held_ -= bits;
        return v;
    }
    bool overrun() const { return overrun_; }

  private:
    const uint8_t* data_;
    const uint8_t* end_;
    uint64_t acc_ = 0;
    int held_ = 0;
    bool overrun_ = false;
};

} // namespace axis::relay
