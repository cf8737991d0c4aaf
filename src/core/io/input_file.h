// Opening an input file: its kind and size are checked on the open descriptor before a byte is
// read, so a device (/dev/zero), a directory or a file too big to hold can never be read whole.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace axis {

// The largest text file read whole into memory (a BVH file): 256 MiB is hours of motion at the
// usual rates, far beyond any real export, and still fits in memory with its parsed values.
constexpr uint64_t kMaxWholeFileBytes = uint64_t(256) << 20;

// Opens `path` for reading ("rb") when it is a regular file of at most `max_bytes`; otherwise
// nullptr with the reason in `error` ("'x' is not a regular file", "'x' is 3 GiB, over ...").
std::FILE* open_input_file(const std::string& path, uint64_t max_bytes, std::string* error);

} // namespace axis
