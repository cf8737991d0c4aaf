#include "csv_writer.h"

#include "core/protocol/calc_fields.h"

#include <cmath>
#include <type_traits>

namespace axis {

namespace {

// "<bone>-<stem>-<axis>" per component, or "<bone>-<stem>" for a u32 field.
void columns(std::string& h, std::string_view bone, const CalcFieldInfo& f) {
    const std::string_view axes = f.axes;
    for (size_t i = 0; i < (axes.empty() ? 1 : axes.size()); ++i) {
        h += ',';
        h += bone;
        h += '-';
        h += f.csv_stem;
        if (!axes.empty()) {
            h += '-';
            h += axes[i];
        }
    }
}

// The Calc columns of one body part, in Axis Studio's order.
template <typename Part> void part_columns(std::string& h, std::string_view bone, uint32_t mask) {
    const Part names_only{};
    for_each_csv_field(names_only, mask, [&](const CalcFieldInfo& f, const auto&) { columns(h, bone, f); });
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
    for (int b = 0; b < f.body_count; ++b) {
        part_columns<CalcBodyPart>(h, name_for(skeleton_, b), f.mask);
    }
    return h;
}

std::string CsvWriter::header(const LegacyCalcFrame& f) const {
    std::string h = kPrefix;
    for (int i = 0; i < f.bone_count; ++i) {
        part_columns<LegacyCalcBone>(h, name_for(SkeletonKind::AxisNeuron, legacy_calc_to_bvh_index(i)),
                                     kLegacyCalcAllFields);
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

template <typename Part> void CsvWriter::part_values(const Part& part, uint32_t mask) {
    for_each_csv_field(part, mask, [this](const CalcFieldInfo&, const auto& v) {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, uint32_t>) {
            std::fprintf(out_, ",%u", v);
        } else {
            for (int i = 0; i < v.length(); ++i) {
                value(v[i]);
            }
        }
    });
}

bool CsvWriter::write(double t, const CalcFrame& f) {
    const uint64_t layout = uint64_t(f.mask & 0xff) << 32 | uint32_t(f.body_count);
    if (kind_ >= 0 ? !accept(2, layout, std::string()) : !accept(2, layout, header(f))) {
        return false;
    }
    prefix(t, f.avatar_index, f.avatar_name.view(), f.frame_index);
    for (int b = 0; b < f.body_count; ++b) {
        part_values(f.parts[size_t(b)], f.mask);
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
        part_values(f.bones[size_t(b)], kLegacyCalcAllFields);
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
