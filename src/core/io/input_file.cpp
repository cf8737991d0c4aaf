#include "input_file.h"

#include <cerrno>
#include <cstring>
#include <sys/stat.h>
#include <sys/types.h>

#ifdef _WIN32
#include <io.h>
#define AXIS_FILENO _fileno
#define AXIS_FSTAT _fstat64
using AxisStat = struct _stat64;
#else
#define AXIS_FILENO fileno
#define AXIS_FSTAT fstat
using AxisStat = struct stat;
#endif

namespace axis {

namespace {
void set(std::string* error, const std::string& text) {
    if (error) {
        *error = text;
    }
}
} // namespace

std::FILE* open_input_file(const std::string& path, uint64_t max_bytes, std::string* error) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) {
        set(error, "cannot open '" + path + "': " + std::strerror(errno));
        return nullptr;
    }
    // Checked on the open file, not the name: nothing can be swapped in between.
    AxisStat st{};
    if (AXIS_FSTAT(AXIS_FILENO(f), &st) != 0) {
        set(error, "cannot open '" + path + "': " + std::strerror(errno));
        std::fclose(f);
        return nullptr;
    }
    if ((st.st_mode & S_IFMT) != S_IFREG) {
        set(error, "'" + path + "' is not a regular file");
        std::fclose(f);
        return nullptr;
    }
    if (uint64_t(st.st_size) > max_bytes) {
        set(error, "'" + path + "' is " + std::to_string(uint64_t(st.st_size)) +
                       " bytes, over the limit of " + std::to_string(max_bytes) + " bytes");
        std::fclose(f);
        return nullptr;
    }
    return f;
}

} // namespace axis
