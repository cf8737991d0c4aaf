#include "frame_json.h"
#include "gen_c_json.h"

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

void vec3(const glm::vec3& v, std::string& out) {
    const float f[3] = {v.x, v.y, v.z};
    floats(f, 3, out);
}

void vec4(const glm::vec4& v, std::string& out) {
    const float f[4] = {v.x, v.y, v.z, v.w};
    floats(f, 4, out);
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
        key("bones", out);
        out += '[';
        for (int i = 0; i < c.body_count; ++i) {
            const CalcBodyPart& p = c.parts[size_t(i)];
            out += i ? ",{" : "{";
            // A leading comma is written by key(); drop it for the first member.
            size_t first = out.size();
            if (c.mask & kCalcUnknown01) {
                key("unknown01", out);
                append_uint(p.unknown01, out);
            }
            if (c.mask & kCalcSensorQuat) {
                key("sensor_quat", out);
                vec4(p.sensor_quat, out);
            }
            if (c.mask & kCalcGyro) {
                key("gyro", out);
                vec3(p.gyro, out);
            }
            if (c.mask & kCalcAccel) {
                key("accel", out);
                vec3(p.accel, out);
            }
            if (c.mask & kCalcVelocity) {
                key("velocity", out);
                vec3(p.velocity, out);
            }
            if (c.mask & kCalcPosition) {
                key("position", out);
                vec3(p.position, out);
            }
            if (c.mask & kCalcBoneQuat) {
                key("bone_quat", out);
                vec4(p.bone_quat, out);
            }
            if (c.mask & kCalcLost) {
                key("lost", out);
                append_uint(p.lost, out);
            }
            if (out.size() > first) {
                out.erase(first, 1);
            }
            out += '}';
        }
        out += ']';
        break;
    }
    case FrameKind::CalcLegacy: {
        const LegacyCalcFrame& l = frame.legacy;
        key("bones", out);
        out += '[';
        for (int i = 0; i < l.bone_count; ++i) {
            const LegacyCalcBone& b = l.bones[size_t(i)];
            out += i ? ",{\"position\":" : "{\"position\":";
            vec3(b.position, out);
            key("velocity", out);
            vec3(b.velocity, out);
            key("quat", out);
            vec4(b.quat_wxyz, out); // members x..w hold w, x, y, z
            key("accel", out);
            vec3(b.accel, out);
            key("gyro", out);
            vec3(b.gyro, out);
            out += '}';
        }
        out += ']';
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
