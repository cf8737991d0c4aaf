// The one rule for where a command may write its output file (record, csv -o, replay --raw,
// bvh -o): an existing file is refused without --force, and a command's own input never, even
// with --force. "The same file" is the same device and inode, not the same name, so links,
// "./x" and symlinks are caught too.
#pragma once

#include <string>
#include <vector>

namespace axis::cli {

// True when `out` may be written. `inputs` are the command's input paths ("-" is stdin). `out`
// "-" is stdout, which is refused only when it is one of the inputs (`... >> input`).
bool output_allowed(const std::string& out, bool force, const std::vector<std::string>& inputs,
                    std::string& why);

// The identity of a file, to tell later whether `path` still names what was opened
// (record: an output removed or replaced during the run is an error, not a success).
struct FileIdentity {
    unsigned long long device = 0, inode = 0;
    bool valid = false;
};
FileIdentity identify(const std::string& path); // "-": stdin
// Empty when `path` still names `id`, else why not ("'x' was removed").
std::string still_there(const std::string& path, const FileIdentity& id);

} // namespace axis::cli
