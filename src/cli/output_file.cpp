#include "output_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#include <sys/types.h>
#ifdef _WIN32
#include <io.h>
#include <windows.h>
#endif

namespace axis::cli {

namespace {

enum class Kind { Missing, Regular, Folder, Other };

// The device and file number of `path` ("-": stdin, or stdout when `for_output`).
Kind look_up(const std::string& path, bool for_output, FileIdentity& id) {
    id = FileIdentity{};
#ifdef _WIN32
    // stat() has no inode on Windows: the volume serial and file index are its equivalent.
    HANDLE h = path == "-"
                   ? HANDLE(_get_osfhandle(for_output ? 1 : 0))
                   : CreateFileA(path.c_str(), 0, FILE_SHARE_READ | FILE_SHARE_WRITE | FILE_SHARE_DELETE,
                                 nullptr, OPEN_EXISTING, FILE_FLAG_BACKUP_SEMANTICS, nullptr);
    if (h == INVALID_HANDLE_VALUE) {
        return Kind::Missing;
    }
    BY_HANDLE_FILE_INFORMATION info{};
    const DWORD type = GetFileType(h);
    const bool ok = type == FILE_TYPE_DISK && GetFileInformationByHandle(h, &info);
    if (path != "-") {
        CloseHandle(h);
    }
    if (!ok) {
        return Kind::Other; // a pipe or a console
    }
    id.device = info.dwVolumeSerialNumber;
    id.inode = (unsigned long long)info.nFileIndexHigh << 32 | info.nFileIndexLow;
    id.valid = true;
    return (info.dwFileAttributes & FILE_ATTRIBUTE_DIRECTORY) ? Kind::Folder : Kind::Regular;
#else
    struct stat st {};
    const int rc = path == "-" ? ::fstat(for_output ? 1 : 0, &st) : ::stat(path.c_str(), &st);
    if (rc != 0) {
        return Kind::Missing;
    }
    id.device = (unsigned long long)st.st_dev;
    id.inode = (unsigned long long)st.st_ino;
    id.valid = true;
    return S_ISREG(st.st_mode) ? Kind::Regular : S_ISDIR(st.st_mode) ? Kind::Folder : Kind::Other;
#endif
}

} // namespace

FileIdentity identify(const std::string& path) {
    FileIdentity id;
    look_up(path, false, id);
    return id;
}

bool output_allowed(const std::string& out, bool force, const std::vector<std::string>& inputs,
                    std::string& why) {
    FileIdentity out_id;
    const Kind kind = look_up(out, true, out_id);
    if (kind == Kind::Missing) {
        return true; // nothing there yet (a missing folder is reported when it is opened)
    }
    const std::string name = out == "-" ? std::string("stdout") : "'" + out + "'";
    if (kind == Kind::Regular) {
        for (const std::string& in : inputs) {
            FileIdentity in_id;
            if (!in.empty() && look_up(in, false, in_id) == Kind::Regular && in_id.device == out_id.device &&
                in_id.inode == out_id.inode) {
                why = name + " is the input " + (in == "-" ? std::string("(stdin)") : "'" + in + "'") +
                      "; it is never overwritten, even with --force";
                return false;
            }
        }
    }
    if (out == "-") {
        return true;
    }
    if (kind == Kind::Folder) {
        why = name + " is a folder";
        return false;
    }
    // A FIFO, a terminal or /dev/null is written to, not overwritten.
    if (kind == Kind::Regular && !force) {
        why = name + " exists; use --force to overwrite it";
        return false;
    }
    return true;
}

std::string still_there(const std::string& path, const FileIdentity& id) {
    if (!id.valid) {
        return "";
    }
    FileIdentity now;
    if (look_up(path, false, now) == Kind::Missing) {
        return "'" + path + "' was removed during the run: the recorded data is lost";
    }
    if (now.device != id.device || now.inode != id.inode) {
        return "'" + path + "' was replaced by another file during the run: the recorded data is not in it";
    }
    return "";
}

} // namespace axis::cli
