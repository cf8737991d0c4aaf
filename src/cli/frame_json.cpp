#include "frame_json.h"
#include "gen_c_json.h"

#include "core/protocol/calc_fields.h"
#include "core/protocol/utf8.h"

#include <cmath>
#include <cstdio>

namespace axis::cli {

namespace {

void append_uint(uint64_t v, std::string& out) {
    char text[24];
    int n = std::snprintf(text, sizeof text, "%llu", static_cast<unsigned long long>(v));
    out.append(text, size_t(n));
}

void key(const char* name, std::string& out) {
    out += ",\"";
    out += name;
    out += "\":";
}

void floats(const float* v, int n, std::string& out) {
    out += '[';
    for (int i = 0; i < n; ++i) {
        if (i) {
            out += ',';
        }
        append_json_float(v[i], out);
    }
    out += ']';
}

// A u32 field as a number, a vector or quaternion as an array in wire order.
void value(uint32_t v, std::string& out) {
    append_uint(v, out);
}

template <glm::length_t N> void value(const glm::vec<N, float>& v, std::string& out) {
    float f[N];
    for (glm::length_t i = 0; i < N; ++i) {
        f[i] = v[i];
    }
    floats(f, N, out);
}

// "bones": one object per body part with the fields of `mask`, keyed as in calc_fields.h.
template <typename Part> void parts(const Part* p, int count, uint32_t mask, std::string& out) {
    key("bones", out);
    out += '[';
    for (int i = 0; i < count; ++i) {
        out += i ? ",{" : "{";
        // A leading comma is written by key(); drop it for the first member.
        const size_t first = out.size();
        for_each_calc_field(p[i], [&](const CalcFieldInfo& f, const auto& v) {
            if (mask & f.bit) {
                key(f.key, out);
                value(v, out);
            }
        });
        if (out.size() > first) {
            out.erase(first, 1);
        }
        out += '}';
    }
    out += ']';
}

} // namespace

void append_json_float(float value, std::string& out) {
    if (!std::isfinite(value)) {
        out += "null";
        return;
    }
    char text[32];
    int n = std::snprintf(text, sizeof text, "%.9g", double(value));
    out.append(text, size_t(n));
}

void append_json_string(std::string_view text, std::string& out) {
    out += '"';
    const auto* s = reinterpret_cast<const unsigned char*>(text.data());
    size_t i = 0;
    while (i < text.size()) {
        unsigned char c = s[i];
        if (c == '"' || c == '\\') {
            out += '\\';
            out += char(c);
            ++i;
        } else if (c < 0x20) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\u%04x", c);
            out += esc;
            ++i;
        } else {
            size_t len = utf8_sequence_length(s + i, text.size() - i);
            if (len == 0) {
                out += "\xEF\xBF\xBD";
                ++i;
            } else {
                out.append(text.data() + i, len);
                i += len;
            }
        }
    }
    out += '"';
}

void append_frame_json(const AnyFrame& frame, std::string& out) {
    out += "{\"kind\":";
    append_json_string(to_string(frame.kind), out);
    key("avatar_index", out);
    append_uint(frame.avatar_index(), out);
    key("avatar_name", out);
    append_json_string(frame.avatar_name(), out);
    if (frame.kind != FrameKind::BvhString) {
        const Version& v = frame.kind == FrameKind::Calc         ? frame.calc.version
                           : frame.kind == FrameKind::CalcLegacy ? frame.legacy.version
                                                                 : frame.bvh.version;
        key("version", out);
        append_json_string(v.to_string(), out);
        key("frame_index", out);
        append_uint(frame.frame_index(), out);
    }
    switch (frame.kind) {
    case FrameKind::Bvh:
    case FrameKind::BvhString: {
        const BvhFrame& b = frame.bvh;
        if (b.timecode) {
            out += ",\"timecode\":{\"hour\":";
            append_uint(b.timecode->hour, out);
            out += ",\"minute\":";
            append_uint(b.timecode->minute, out);
            out += ",\"second\":";
            append_uint(b.timecode->second, out);
            out += ",\"frame\":";
            append_uint(b.timecode->frame, out);
            out += ",\"rate_code\":";
            append_uint(b.timecode->rate_code, out);
            out += '}';
        }
        key("with_disp", out);
        out += b.with_disp ? "true" : "false";
        key("with_ref", out);
        out += b.with_ref ? "true" : "false";
        key("data_count", out);
        append_uint(b.data_count, out);
        key("values", out);
        floats(b.values.data(), b.data_count, out);
        if (b.generation == HeaderGeneration::C) {
            append_gen_c_json(b.gen_c, out);
        }
        break;
    }
    case FrameKind::Calc: {
        const CalcFrame& c = frame.calc;
        key("category", out);
        append_uint(c.category, out);
        key("mask", out);
        append_uint(c.mask, out);
        parts(c.parts.data(), c.body_count, c.mask, out);
        break;
    }
    case FrameKind::CalcLegacy: {
        const LegacyCalcFrame& l = frame.legacy;
        parts(l.bones.data(), l.bone_count, kLegacyCalcAllFields, out);
        if (l.extra_count > 0) {
            key("extra", out);
            floats(l.extra.data(), l.extra_count, out);
        }
        break;
    }
    }
    out += '}';
}

} // namespace axis::cli
