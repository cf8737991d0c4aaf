#include "csv_writer.h"

#include <cmath>

namespace axis {

namespace {

const char* const kXyz[] = {"x", "y", "z"};
const char* const kXyzw[] = {"x", "y", "z", "w"};
const char* const kWxyz[] = {"w", "x", "y", "z"};

void columns(std::string& h, std::string_view bone, const char* field, const char* const* axes, int n) {
    for (int i = 0; i < n; ++i) {
        h += ',';
        h += bone;
        h += '-';
        h += field;
        h += '-';
        h += axes[i];
    }
}

std::string name_for(SkeletonKind kind, int bone) {
    return bone >= 0 && bone < kBoneCount ? std::string(bone_table(kind).names[size_t(bone)])
                                          : "Part" + std::to_string(bone);
}

// Quoted when needed, so names with commas or quotes stay one field. A cell that a spreadsheet
// would run as a formula (it starts with = + - @, or a tab or CR) gets a leading apostrophe:
// avatar names come from the peer.
void csv_text(std::FILE* out, std::string_view text) {
    const bool formula =
        !text.empty() && std::string_view("=+-@\t\r").find(text[0]) != std::string_view::npos;
    bool quote = text.find_first_of(",\"\r\n") != std::string_view::npos;
    if (!quote) {
        if (formula) {
            std::fputc('\'', out);
        }
        std::fwrite(text.data(), 1, text.size(), out);
        return;
    }
    std::fputc('"', out);
    if (formula) {
        std::fputc('\'', out);
    }
    for (char c : text) {
        if (c == '"') {
            std::fputc('"', out);
        }
        std::fputc(c, out);
    }
    std::fputc('"', out);
}

const char* const kPrefix = "Timestamp,Avatar-Index,Avatar-Name,Frame-Index";

} // namespace

CsvWriter::CsvWriter(std::FILE* out, SkeletonKind skeleton, RotationOrder order)
    : out_(out), skeleton_(skeleton), order_(order) {}

std::string CsvWriter::header(const CalcFrame& f) const {
    std::string h = kPrefix;
    const uint32_t m = f.mask & 0xff;
    for (int b = 0; b < f.body_count; ++b) {
        const std::string bone = name_for(skeleton_, b);
        if (m & kCalcLost) {
            h += "," + bone + "-Sensor-Lost";
        }
        if (m & kCalcSensorQuat) {
            columns(h, bone, "Sensor-Quat", kXyzw, 4);
        }
        if (m & kCalcGyro) {
            columns(h, bone, "Sensor-Gyro", kXyz, 3);
        }
        if (m & kCalcAccel) {
            columns(h, bone, "Sensor-Acce", kXyz, 3);
        }
        if (m & kCalcVelocity) {
            columns(h, bone, "Joint-Velo", kXyz, 3);
        }
        if (m & kCalcPosition) {
            columns(h, bone, "Joint-Posi", kXyz, 3);
        }
        if (m & kCalcBoneQuat) {
            columns(h, bone, "Bone-Quat", kXyzw, 4);
        }
    }
    return h;
}

std::string CsvWriter::header(const LegacyCalcFrame& f) const {
    std::string h = kPrefix;
    for (int i = 0; i < f.bone_count; ++i) {
        const std::string bone = name_for(SkeletonKind::AxisNeuron, legacy_calc_to_bvh_index(i));
        columns(h, bone, "Joint-Posi", kXyz, 3);
        columns(h, bone, "Joint-Velo", kXyz, 3);
        columns(h, bone, "Bone-Quat", kWxyz, 4);
        columns(h, bone, "Sensor-Acce", kXyz, 3);
        columns(h, bone, "Sensor-Gyro", kXyz, 3);
    }
    for (int i = 0; i < f.extra_count; ++i) {
        h += ",Extra-" + std::to_string(i);
    }
    return h;
}

std::string CsvWriter::header(const BvhFrame& f) const {
    std::string h = kPrefix;
    const int joints = f.joint_count();
    if (joints <= 0 || f.layout().value_count(joints) != f.data_count) {
        // Not one of the known layouts: number the values instead of guessing bones.
        for (int i = 0; i < f.data_count; ++i) {
            h += ",Value-" + std::to_string(i);
        }
        return h;
    }
    const std::string_view order = to_string(order_);
    auto rotations = [&](const std::string& bone) {
        for (char axis : order) {
            h += "," + bone + "-" + axis + "rotation";
        }
    };
    if (f.with_ref) {
        h += ",Reference-Xposition,Reference-Yposition,Reference-Zposition";
        rotations("Reference");
    }
    for (int b = 0; b < f.joint_count(); ++b) {
        const std::string bone = name_for(skeleton_, b);
        if (f.has_position(b)) {
            h += "," + bone + "-Xposition," + bone + "-Yposition," + bone + "-Zposition";
        }
        rotations(bone);
    }
    return h;
}

bool CsvWriter::accept(int kind, uint64_t layout, const std::string& header_line) {
    if (kind_ < 0) {
        kind_ = kind;
        layout_ = layout;
        std::fputs(header_line.c_str(), out_);
        std::fputc('\n', out_);
        return true;
    }
    if (kind != kind_ || layout != layout_) {
        ++skipped_;
        return false;
    }
    return true;
}

void CsvWriter::prefix(double t, uint32_t avatar_index, std::string_view name, uint32_t frame_index) {
    std::fprintf(out_, "%.6f,%u,", t, avatar_index);
    csv_text(out_, name);
    std::fprintf(out_, ",%u", frame_index);
}

void CsvWriter::value(float v) {
    if (std::isfinite(v)) {
        std::fprintf(out_, ",%.9g", double(v));
    } else {
        std::fputs(",", out_); // empty cell: most tools read it as missing
    }
}

bool CsvWriter::write(double t, const CalcFrame& f) {
    const uint64_t layout = uint64_t(f.mask & 0xff) << 32 | uint32_t(f.body_count);
    if (kind_ >= 0 ? !accept(2, layout, std::string()) : !accept(2, layout, header(f))) {
        return false;
    }
    prefix(t, f.avatar_index, f.avatar_name.view(), f.frame_index);
    const uint32_t m = f.mask & 0xff;
    for (int b = 0; b < f.body_count; ++b) {
        const CalcBodyPart& p = f.parts[size_t(b)];
        if (m & kCalcLost) {
            std::fprintf(out_, ",%u", p.lost);
        }
        if (m & kCalcSensorQuat) {
            for (int i = 0; i < 4; ++i) {
                value(p.sensor_quat[i]);
            }
        }
        const glm::vec3* vecs[] = {&p.gyro, &p.accel, &p.velocity, &p.position};
        const uint8_t bits[] = {kCalcGyro, kCalcAccel, kCalcVelocity, kCalcPosition};
        for (int k = 0; k < 4; ++k) {
            if (m & bits[k]) {
                for (int i = 0; i < 3; ++i) {
                    value((*vecs[k])[i]);
                }
            }
        }
        if (m & kCalcBoneQuat) {
            for (int i = 0; i < 4; ++i) {
                value(p.bone_quat[i]);
            }
        }
    }
    std::fputc('\n', out_);
    ++rows_;
    return true;
}

bool CsvWriter::write(double t, const LegacyCalcFrame& f) {
    const uint64_t layout = uint64_t(f.bone_count) << 32 | uint32_t(f.extra_count);
    if (kind_ >= 0 ? !accept(3, layout, std::string()) : !accept(3, layout, header(f))) {
        return false;
    }
    prefix(t, f.avatar_index, f.avatar_name.view(), f.frame_index);
    for (int b = 0; b < f.bone_count; ++b) {
        const LegacyCalcBone& bone = f.bones[size_t(b)];
        for (const glm::vec3* v : {&bone.position, &bone.velocity}) {
            for (int i = 0; i < 3; ++i) {
                value((*v)[i]);
            }
        }
        for (int i = 0; i < 4; ++i) {
            value(bone.quat_wxyz[i]);
        }
        for (const glm::vec3* v : {&bone.accel, &bone.gyro}) {
            for (int i = 0; i < 3; ++i) {
                value((*v)[i]);
            }
        }
    }
    for (int i = 0; i < f.extra_count; ++i) {
        value(f.extra[size_t(i)]);
    }
    std::fputc('\n', out_);
    ++rows_;
    return true;
}

bool CsvWriter::write(double t, const BvhFrame& f) {
    const uint64_t layout = uint64_t(f.data_count) << 8 | (f.with_disp ? 2 : 0) | (f.with_ref ? 1 : 0);
    if (kind_ >= 0 ? !accept(1, layout, std::string()) : !accept(1, layout, header(f))) {
        return false;
    }
    prefix(t, f.avatar_index, f.avatar_name.view(), f.frame_index);
    for (int i = 0; i < f.data_count; ++i) {
        value(f.values[size_t(i)]);
    }
    std::fputc('\n', out_);
    ++rows_;
    return true;
}

} // namespace axis
