#include "support/shared_data.h"

#include <cstdio>
#include <cstdlib>
#include <sys/stat.h>
#ifdef _WIN32
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#else
#include <unistd.h>
#endif
#ifndef S_ISDIR // MSVC
#define S_ISDIR(m) (((m)&S_IFMT) == S_IFDIR)
#endif

namespace axis::test {

namespace {
bool is_dir(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string parent(const std::string& path) {
    size_t slash = path.find_last_of('/');
    return slash == std::string::npos || slash == 0 ? std::string("/") : path.substr(0, slash);
}
} // namespace

std::string shared_data_dir() {
    if (const char* env = std::getenv("AXIS_SHARED_DATA"); env && *env) {
        std::string dir = env;
        return is_dir(dir) ? dir + "/" : std::string();
    }
    // The runner lives in <root>/build/<variant>/tests/; also try the working directory as root.
    char exe[4096];
#ifdef _WIN32
    long n = long(GetModuleFileNameA(nullptr, exe, sizeof exe - 1));
    for (long i = 0; i < n; ++i) {
        exe[i] = exe[i] == '\\' ? '/' : exe[i];
    }
#else
    ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
#endif
    std::string candidates[2] = {"../shared/data", ""};
    if (n > 0) {
        exe[n] = 0;
        candidates[1] = parent(parent(parent(parent(exe)))) + "/../shared/data";
    }
    for (const std::string& c : candidates) {
        if (!c.empty() && is_dir(c)) {
            return c + "/";
        }
    }
    return {};
}

bool shared_data_absent(const char* what) {
    if (!shared_data_dir().empty()) {
        return false;
    }
    std::printf("SKIPPED: %s: ../shared/data not found (set AXIS_SHARED_DATA)\n", what);
    return true;
}

bool read_text_file(const std::string& path, std::string& out) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) {
        return false;
    }
    out.clear();
    char buf[65536];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
        out.append(buf, n);
    }
    std::fclose(f);
    return true;
}

} // namespace axis::test
