#include "bvh_file.h"
#include "input_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace axis {

int BvhFile::channel_count() const {
    int n = 0;
    for (const auto& j : joints) {
        n += int(j.channels.size());
    }
    return n;
}

int BvhFile::find_joint(std::string_view name) const {
    for (size_t i = 0; i < joints.size(); ++i) {
        if (joints[i].name == name) {
            return int(i);
        }
    }
    return -1;
}

namespace {

bool fail(std::string* error, int line, const std::string& what) {
    if (error) {
        *error = "BVH line " + std::to_string(line) + ": " + what;
    }
    return false;
}

bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) {
        s.remove_prefix(1);
    }
    while (!s.empty() && is_space(s.back())) {
        s.remove_suffix(1);
    }
    return s;
}

// Splits one line into whitespace-separated tokens (views into the line).
int split(std::string_view line, std::string_view* tokens, int max_tokens) {
    int n = 0;
    size_t i = 0;
    while (i < line.size() && n < max_tokens) {
        while (i < line.size() && is_space(line[i])) {
            ++i;
        }
        size_t start = i;
        while (i < line.size() && !is_space(line[i])) {
            ++i;
        }
        if (i > start) {
            tokens[n++] = line.substr(start, i - start);
        }
    }
    return n;
}

// The whole token as a number, through strtof or strtod (which need a terminated copy).
template <class T, class Convert> bool parse_number(std::string_view token, T& out, Convert convert) {
    char buf[64];
    if (token.empty() || token.size() >= sizeof(buf)) {
        return false;
    }
    std::memcpy(buf, token.data(), token.size());
    buf[token.size()] = 0;
    char* end = nullptr;
    out = convert(buf, &end);
    return end == buf + token.size();
}

bool parse_float(std::string_view token, float& out) {
    return parse_number(token, out, [](const char* s, char** end) { return std::strtof(s, end); });
}

bool parse_double(std::string_view token, double& out) {
    return parse_number(token, out, [](const char* s, char** end) { return std::strtod(s, end); });
}

char lower(char c) {
    return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c;
}

bool ieq(std::string_view a, const char* b) {
    size_t n = std::strlen(b);
    if (a.size() != n) {
        return false;
    }
    for (size_t i = 0; i < n; ++i) {
        if (lower(a[i]) != lower(b[i])) {
            return false;
        }
    }
    return true;
}

struct LineReader {
    std::string_view text;
    size_t pos = 0;
    int line = 0;
    bool next(std::string_view& out) {
        if (pos >= text.size()) {
            return false;
        }
        size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) {
            end = text.size();
        }
        out = text.substr(pos, end - pos);
        pos = end + 1;
        ++line;
        return true;
    }
};

} // namespace

bool parse_bvh(std::string_view text, BvhFile& out, std::string* error) {
    out = BvhFile{};
    LineReader lr{text};
    std::string_view line;
    std::string_view tok[16];

    // Header.
    bool seen = false;
    while (lr.next(line)) {
        if (trim(line).empty()) {
            continue;
        }
        if (!ieq(trim(line), "HIERARCHY")) {
            return fail(error, lr.line, "expected HIERARCHY");
        }
        seen = true;
        break;
    }
    if (!seen) {
        return fail(error, lr.line, "empty file");
    }

    // Hierarchy: a stack of open blocks; -2 marks an End Site block.
    std::vector<int> stack;
    int pending = -3; // joint (or -2 End Site) waiting for its '{'
    bool motion = false;
    while (lr.next(line)) {
        std::string_view t = trim(line);
        if (t.empty()) {
            continue;
        }
        int n = split(t, tok, 16);
        if (ieq(tok[0], "ROOT") || ieq(tok[0], "JOINT")) {
            if (pending != -3) {
                return fail(error, lr.line, "expected '{'");
            }
            if (ieq(tok[0], "JOINT") && stack.empty()) {
                return fail(error, lr.line, "JOINT outside any ROOT");
            }
            if (!stack.empty() && stack.back() == -2) {
                return fail(error, lr.line, "JOINT inside an End Site");
            }
            std::string_view name = trim(t.substr(tok[0].size()));
            bool opens = false;
            if (!name.empty() && name.back() == '{') {
                name = trim(name.substr(0, name.size() - 1));
                opens = true;
            }
            if (name.empty()) {
                return fail(error, lr.line, "joint without a name");
            }
            BvhJoint j;
            j.name = std::string(name);
            j.parent = stack.empty() ? -1 : stack.back();
            out.joints.push_back(std::move(j));
            int idx = int(out.joints.size()) - 1;
            if (opens) {
                stack.push_back(idx);
            } else {
                pending = idx;
            }
        } else if (ieq(tok[0], "End")) {
            if (n < 2 || !ieq(tok[1], "Site") || stack.empty() || stack.back() < 0 || pending != -3) {
                return fail(error, lr.line, "misplaced End Site");
            }
            if (out.joints[size_t(stack.back())].has_end_site) {
                return fail(error, lr.line, "second End Site in one joint");
            }
            out.joints[size_t(stack.back())].has_end_site = true;
            if (n >= 3 && tok[2] == "{") {
                stack.push_back(-2);
            } else {
                pending = -2;
            }
        } else if (tok[0] == "{") {
            if (pending == -3 || n != 1) {
                return fail(error, lr.line, "unexpected '{'");
            }
            stack.push_back(pending);
            pending = -3;
        } else if (tok[0] == "}") {
            if (stack.empty() || pending != -3 || n != 1) {
                return fail(error, lr.line, "unexpected '}'");
            }
            stack.pop_back();
        } else if (ieq(tok[0], "OFFSET")) {
            glm::vec3 v;
            if (stack.empty() || n != 4 || !parse_float(tok[1], v.x) || !parse_float(tok[2], v.y) ||
                !parse_float(tok[3], v.z)) {
                return fail(error, lr.line, "bad OFFSET");
            }
            if (stack.back() == -2) {
                out.joints[size_t(stack[stack.size() - 2])].end_site = v;
            } else {
                out.joints[size_t(stack.back())].offset = v;
            }
        } else if (ieq(tok[0], "CHANNELS")) {
            if (stack.empty() || stack.back() < 0 || n < 2) {
                return fail(error, lr.line, "misplaced CHANNELS");
            }
            int count = std::atoi(std::string(tok[1]).c_str());
            if (count < 0 || count > 6 || n != 2 + count) {
                return fail(error, lr.line, "bad CHANNELS count");
            }
            auto& ch = out.joints[size_t(stack.back())].channels;
            if (!ch.empty()) {
                return fail(error, lr.line, "second CHANNELS in one joint");
            }
            for (int i = 0; i < count; ++i) {
                BvhChannel c;
                if (!parse_channel_name(tok[2 + i], c)) {
                    return fail(error, lr.line, "unknown channel " + std::string(tok[2 + i]));
                }
                ch.push_back(c);
            }
        } else if (ieq(tok[0], "MOTION")) {
            if (!stack.empty() || pending != -3) {
                return fail(error, lr.line, "MOTION inside an open block");
            }
            motion = true;
            break;
        } else {
            return fail(error, lr.line, "unexpected '" + std::string(tok[0]) + "'");
        }
    }
    if (!motion) {
        return fail(error, lr.line, "missing MOTION");
    }
    if (out.joints.empty()) {
        return fail(error, lr.line, "no joints");
    }

    // "Frames: N" and "Frame Time: t".
    auto next_nonempty = [&](std::string_view& l) {
        while (lr.next(l)) {
            if (!trim(l).empty()) {
                return true;
            }
        }
        return false;
    };
    if (!next_nonempty(line)) {
        return fail(error, lr.line, "missing Frames:");
    }
    int n = split(trim(line), tok, 16);
    if (n != 2 || !ieq(tok[0], "Frames:")) {
        return fail(error, lr.line, "expected 'Frames: N'");
    }
    {
        double f;
        if (!parse_double(tok[1], f) || f < 0 || f != double(int(f))) {
            return fail(error, lr.line, "bad frame count");
        }
        out.frame_count = int(f);
    }
    if (!next_nonempty(line)) {
        return fail(error, lr.line, "missing Frame Time:");
    }
    n = split(trim(line), tok, 16);
    if (n != 3 || !ieq(tok[0], "Frame") || !ieq(tok[1], "Time:") || !parse_double(tok[2], out.frame_time)) {
        return fail(error, lr.line, "expected 'Frame Time: t'");
    }

    const size_t per_frame = size_t(out.channel_count());
    const size_t total = per_frame * size_t(out.frame_count);
    if (per_frame == 0 && out.frame_count > 0) {
        return fail(error, lr.line, "frames but no channels");
    }
    if (total > (size_t(1) << 31)) {
        return fail(error, lr.line, "too many values");
    }
    // Every value takes at least two characters, so an absurd "Frames:" cannot reserve gigabytes.
    const size_t left = text.size() > lr.pos ? text.size() - lr.pos : 0;
    out.motion.reserve(std::min(total, left / 2 + 1));
    size_t row_values = 0;
    int row_line = lr.line;
    while (lr.next(line)) {
        std::string_view rest = line;
        size_t i = 0;
        while (i < rest.size()) {
            while (i < rest.size() && is_space(rest[i])) {
                ++i;
            }
            size_t s = i;
            while (i < rest.size() && !is_space(rest[i])) {
                ++i;
            }
            if (i == s) {
                break;
            }
            float v;
            if (!parse_float(rest.substr(s, i - s), v)) {
                return fail(error, lr.line, "bad number '" + std::string(rest.substr(s, i - s)) + "'");
            }
            if (out.motion.size() >= total) {
                return fail(error, lr.line, "more motion values than Frames x channels");
            }
            out.motion.push_back(v);
            ++row_values;
        }
        row_line = lr.line;
    }
    (void)row_values;
    if (out.motion.size() != total) {
        return fail(error, row_line,
                    "expected " + std::to_string(total) + " motion values, found " +
                        std::to_string(out.motion.size()));
    }
    return true;
}

bool read_bvh_file(const std::string& path, BvhFile& out, std::string* error) {
    FILE* f = open_input_file(path, kMaxWholeFileBytes, error); // read whole: kind and size first
    if (!f) {
        return false;
    }
    std::string text;
    char buf[65536];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) {
        text.append(buf, n);
    }
    bool read_error = std::ferror(f) != 0;
    std::fclose(f);
    if (read_error) {
        if (error) {
            *error = "cannot read " + path;
        }
        return false;
    }
    return parse_bvh(text, out, error);
}

namespace {

// Shortest decimal (from 6 digits up to max_digits, which always round-trips) that reads back as
// the same float / double.
template <class T, class Convert> void append_shortest(std::string& s, T v, int max_digits, Convert convert) {
    char buf[48];
    for (int prec = 6; prec <= max_digits; ++prec) {
        std::snprintf(buf, sizeof(buf), "%.*g", prec, double(v));
        if (convert(buf, nullptr) == v) {
            break;
        }
    }
    s += buf;
}

void append_float(std::string& s, float v) {
    append_shortest(s, v, 9, [](const char* text, char** end) { return std::strtof(text, end); });
}

void append_double(std::string& s, double v) {
    append_shortest(s, v, 17, [](const char* text, char** end) { return std::strtod(text, end); });
}

void append_vec(std::string& s, const glm::vec3& v) {
    append_float(s, v.x);
    s += ' ';
    append_float(s, v.y);
    s += ' ';
    append_float(s, v.z);
}

void open_joint(std::string& s, const BvhJoint& joint, size_t depth) {
    std::string ind(depth < 32 ? depth : 32, '\t'); // capped: deep files would grow quadratically
    s += ind + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n" + ind + "{\n" + ind + "\tOFFSET ";
    append_vec(s, joint.offset);
    s += "\n" + ind + "\tCHANNELS " + std::to_string(joint.channels.size());
    for (BvhChannel c : joint.channels) {
        s += ' ';
        s += channel_name(c);
    }
    s += '\n';
}

void close_joint(std::string& s, const BvhJoint& joint, size_t depth) {
    std::string ind(depth < 32 ? depth : 32, '\t'); // capped: deep files would grow quadratically
    if (joint.has_end_site) {
        s += ind + "\tEnd Site\n" + ind + "\t{\n" + ind + "\t\tOFFSET ";
        append_vec(s, joint.end_site);
        s += "\n" + ind + "\t}\n";
    }
    s += ind + "}\n";
}

} // namespace

std::vector<int> append_bvh_hierarchy(std::string& s, const BvhFile& file) {
    const size_t n = file.joints.size();
    std::vector<std::vector<int>> children(n);
    std::vector<int> first_column(n);
    int col = 0;
    for (size_t i = 0; i < n; ++i) {
        int p = file.joints[i].parent;
        if (p >= 0 && size_t(p) < n) {
            children[size_t(p)].push_back(int(i));
        }
        first_column[i] = col;
        col += int(file.joints[i].channels.size());
    }
    // Depth-first without recursion (a hostile file may nest deeply). The motion columns follow the
    // order the joints are written in, so a file whose joints are not depth-first still reads back right.
    s += "HIERARCHY\n";
    std::vector<int> columns;
    columns.reserve(size_t(col));
    auto add_columns = [&](int j) {
        for (size_t c = 0; c < file.joints[size_t(j)].channels.size(); ++c) {
            columns.push_back(first_column[size_t(j)] + int(c));
        }
    };
    struct Open {
        int joint;
        size_t next_child;
    };
    std::vector<Open> stack;
    for (size_t r = 0; r < n; ++r) {
        if (file.joints[r].parent >= 0 && size_t(file.joints[r].parent) < n) {
            continue;
        }
        stack.push_back({int(r), 0});
        open_joint(s, file.joints[r], 0);
        add_columns(int(r));
        while (!stack.empty()) {
            const int j = stack.back().joint;
            if (stack.back().next_child < children[size_t(j)].size()) {
                const int c = children[size_t(j)][stack.back().next_child++];
                stack.push_back({c, 0});
                open_joint(s, file.joints[size_t(c)], stack.size() - 1);
                add_columns(c);
            } else {
                close_joint(s, file.joints[size_t(j)], stack.size() - 1);
                stack.pop_back();
            }
        }
    }
    s += "MOTION\n";
    return columns;
}

void append_bvh_row(std::string& s, const float* row, const std::vector<int>& columns) {
    bool first = true;
    for (int c : columns) {
        if (!first) {
            s += ' ';
        }
        first = false;
        append_float(s, row[c]);
    }
    s += '\n';
}

void append_bvh_frame_time(std::string& s, double frame_time) {
    append_double(s, frame_time);
}

std::string write_bvh(const BvhFile& file) {
    std::string s;
    const std::vector<int> columns = append_bvh_hierarchy(s, file);
    s += "Frames: " + std::to_string(file.frame_count) + "\nFrame Time: ";
    append_bvh_frame_time(s, file.frame_time);
    s += '\n';
    s.reserve(s.size() + file.motion.size() * 11);
    for (int f = 0; f < file.frame_count; ++f) {
        append_bvh_row(s, file.frame(f), columns);
    }
    return s;
}

bool write_bvh_file(const std::string& path, const BvhFile& file, std::string* error) {
    std::string text = write_bvh(file);
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        if (error) {
            *error = "cannot create " + path + ": " + std::strerror(errno);
        }
        return false;
    }
    bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    ok = std::fclose(f) == 0 && ok;
    if (!ok && error) {
        *error = "cannot write " + path;
    }
    return ok;
}

} // namespace axis
