#include "axis_mocap_calc_csv.h"

#include "assign_changed.h"
#include "bind_macros.h"
#include "godot_conversions.h"

#include "core/io/csv_writer.h"
#include "core/live/calc_taps.h"
#include "core/protocol/calc_fields.h"

#include <godot_cpp/classes/project_settings.hpp>
#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/variant/packed_int32_array.hpp>
#include <godot_cpp/variant/packed_vector3_array.hpp>
#include <godot_cpp/variant/packed_vector4_array.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <type_traits>

namespace godot {

namespace {

// The packed array get_calc_frame() uses for a field of this member type.
template <typename T> struct Packed;
template <> struct Packed<uint32_t> {
    using Array = PackedInt32Array;
    static constexpr Variant::Type kType = Variant::PACKED_INT32_ARRAY;
    static uint32_t to_core(int32_t v) { return uint32_t(v); }
};
template <> struct Packed<glm::vec3> {
    using Array = PackedVector3Array;
    static constexpr Variant::Type kType = Variant::PACKED_VECTOR3_ARRAY;
    static glm::vec3 to_core(const Vector3& v) { return axis_godot::to_glm(v); }
};
template <> struct Packed<glm::vec4> {
    using Array = PackedVector4Array;
    static constexpr Variant::Type kType = Variant::PACKED_VECTOR4_ARRAY;
    static glm::vec4 to_core(const Vector4& v) { return {v.x, v.y, v.z, v.w}; }
};

// get_calc_frame()'s arrays, one per row of the Calc field table (nil where it has none).
using FieldArrays = std::array<Variant, axis::kCalcFields.size()>;

// Entry `part` of a field's array, if the array is there, of its field's type and long enough.
template <typename T>
bool read_entry(const FieldArrays& arrays, const axis::CalcFieldInfo& f, int64_t part, T& out) {
    const Variant& v = arrays[size_t(&f - axis::kCalcFields.data())];
    if (v.get_type() != Packed<T>::kType) {
        return false;
    }
    const typename Packed<T>::Array array = v;
    if (part >= array.size()) {
        return false;
    }
    out = Packed<T>::to_core(array[part]);
    return true;
}

// A Godot path (res://, user:// or native) opened for writing bytes.
std::FILE* open_for_writing(const String& path) {
    const String native = ProjectSettings::get_singleton()->globalize_path(path);
#ifdef _WIN32
    return _wfopen(reinterpret_cast<const wchar_t*>(native.utf16().get_data()), L"wb");
#else
    return std::fopen(native.utf8().get_data(), "wb");
#endif
}

} // namespace

void AxisMocapCalcCsv::set_max_frames(int p_max_frames) {
    if (!axis_godot::assign_changed(max_frames, std::max(1, p_max_frames))) {
        return;
    }
    while (int(frames.size()) > max_frames) {
        frames.pop_front();
    }
}

bool AxisMocapCalcCsv::capture(const Dictionary& p_frame, double p_time) {
    if (p_frame.is_empty()) {
        return false;
    }
    // Without a frame counter, an unchanged position array is taken to be the same frame.
    const Variant key =
        p_frame.has("frame_index") ? p_frame["frame_index"] : Variant(p_frame.get("position", 0).hash());
    if (last_key.get_type() != Variant::NIL && key == last_key) {
        return false;
    }
    last_key = key;
    Kept kept;
    kept.time = p_time;
    kept.frame_index = uint32_t(int64_t(p_frame.get("frame_index", 0)));
    // Legacy (Axis Neuron) frames carry no mask; they are written with every Axis Studio field.
    kept.mask = uint32_t(int64_t(p_frame.get("mask", 0xFE))) & 0xFF;
    FieldArrays arrays;
    for (size_t k = 0; k < arrays.size(); ++k) {
        arrays[k] = p_frame.get(axis::kCalcFields[k].key, Variant());
    }
    // As many parts as the longest array; a missing or short array leaves the field's default.
    for (int64_t part = 0; part < axis::kMaxCalcBodyParts; ++part) {
        axis::CalcBodyPart p;
        bool any = false;
        axis::for_each_calc_field(p, [&](const axis::CalcFieldInfo& f, auto& member) {
            any = read_entry(arrays, f, part, member) || any;
        });
        if (!any) {
            break;
        }
        kept.parts.push_back(p);
    }
    keep(std::move(kept));
    return true;
}

int AxisMocapCalcCsv::capture_calc_tap(const Ref<AxisMocapCalcTap>& p_tap) {
    ERR_FAIL_COND_V(p_tap.is_null(), 0);
    int count = 0;
    while (const axis::CalcTapFrame* f = p_tap->next_frame()) {
        Kept kept;
        kept.time = f->info.receive_ns * 1e-9;
        kept.frame_index = f->frame_index();
        if (const axis::CalcFrame* calc = f->calc()) {
            kept.mask = calc->mask & 0xFF;
            kept.parts.assign(calc->parts.begin(), calc->parts.begin() + calc->body_count);
        } else {
            // As capture() keeps a legacy frame: every Axis Studio field, the bone quaternion twice.
            const axis::LegacyCalcFrame& legacy = *f->legacy();
            kept.mask = 0xFE;
            kept.parts.resize(size_t(legacy.bone_count));
            for (int i = 0; i < legacy.bone_count; ++i) {
                const axis::LegacyCalcBone& b = legacy.bones[size_t(i)];
                axis::CalcBodyPart& p = kept.parts[size_t(i)];
                p.sensor_quat = p.bone_quat = b.quat_xyzw();
                p.gyro = b.gyro;
                p.accel = b.accel;
                p.velocity = b.velocity;
                p.position = b.position;
            }
        }
        keep(std::move(kept));
        ++count;
    }
    return count;
}

void AxisMocapCalcCsv::keep(Kept&& p_kept) {
    frames.push_back(std::move(p_kept));
    if (int(frames.size()) > max_frames) {
        frames.pop_front();
    }
}

void AxisMocapCalcCsv::clear() {
    frames.clear();
    last_key = Variant();
}

Error AxisMocapCalcCsv::write(const String& p_path, mocap_enums::AxisMocapReceiver::SkeletonKind p_skeleton,
                              int p_avatar_index, const String& p_avatar_name) const {
    std::FILE* out = open_for_writing(p_path);
    if (out == nullptr) {
        return ERR_FILE_CANT_OPEN;
    }
    axis::CsvWriter writer(out, axis_godot::to_core(p_skeleton));
    auto frame = std::make_unique<axis::CalcFrame>();
    frame->category = 1;
    frame->avatar_index = uint32_t(std::max(0, p_avatar_index));
    frame->avatar_name.assign(p_avatar_name.utf8().get_data());
    for (const Kept& kept : frames) {
        frame->frame_index = kept.frame_index;
        frame->mask = kept.mask;
        frame->body_count = int(kept.parts.size());
        std::copy(kept.parts.begin(), kept.parts.end(), frame->parts.begin());
        // Frames whose mask or part count differ from the first one's are skipped by the writer.
        writer.write(kept.time - frames.front().time, *frame);
    }
    const bool failed = std::ferror(out) != 0;
    return std::fclose(out) != 0 || failed ? ERR_FILE_CANT_WRITE : OK;
}

void AxisMocapCalcCsv::_bind_methods() {
    AXIS_BIND_METHOD(capture, "frame", "time");
    AXIS_BIND_METHOD(capture_calc_tap, "tap");
    AXIS_BIND_METHODS(get_frame_count, clear);
    AXIS_BIND_METHOD_DEFVAL(write, ("path", "skeleton", "avatar_index", "avatar_name"),
                            DEFVAL(mocap_enums::AxisMocapReceiver::SKELETON_AXIS_STUDIO), DEFVAL(0),
                            DEFVAL(String()));
    AXIS_BIND_PROPERTY_RANGE(INT, max_frames, "max_frames", "1,1000000,or_greater");
}

} // namespace godot
