#include "calc_dictionary.h"

#include "godot_conversions.h"

#include <godot_cpp/variant/packed_int32_array.hpp>
#include <godot_cpp/variant/packed_vector3_array.hpp>
#include <godot_cpp/variant/packed_vector4_array.hpp>

using namespace godot;

namespace axis_godot {

namespace {

// The per-part arrays, sized once and filled by index (no push_back reallocations).
struct PartArrays {
    PackedVector4Array sensor_quat, bone_quat;
    PackedVector3Array gyro, accel, velocity, position;
    PackedInt32Array lost;

    explicit PartArrays(int count) {
        for (auto* a : {&sensor_quat, &bone_quat}) {
            a->resize(count);
        }
        for (auto* a : {&gyro, &accel, &velocity, &position}) {
            a->resize(count);
        }
        lost.resize(count);
    }
    void set(int i, const glm::vec4& sensor, const glm::vec4& bone, const glm::vec3& g, const glm::vec3& a,
             const glm::vec3& v, const glm::vec3& p, uint32_t l) {
        sensor_quat.set(i, to_godot(sensor));
        bone_quat.set(i, to_godot(bone));
        gyro.set(i, to_godot(g));
        accel.set(i, to_godot(a));
        velocity.set(i, to_godot(v));
        position.set(i, to_godot(p));
        lost.set(i, int32_t(l));
    }
    void store(Dictionary& out) const {
        out["sensor_quat"] = sensor_quat;
        out["bone_quat"] = bone_quat;
        out["gyro"] = gyro;
        out["accel"] = accel;
        out["velocity"] = velocity;
        out["position"] = position;
        out["lost"] = lost;
    }
};

} // namespace

Dictionary calc_dictionary(const axis::CalcFrame& frame) {
    PartArrays arrays(frame.body_count);
    for (int i = 0; i < frame.body_count; ++i) {
        const axis::CalcBodyPart& p = frame.parts[size_t(i)];
        arrays.set(i, p.sensor_quat, p.bone_quat, p.gyro, p.accel, p.velocity, p.position, p.lost);
    }
    Dictionary result;
    result["frame_index"] = int64_t(frame.frame_index);
    result["mask"] = int64_t(frame.mask);
    arrays.store(result);
    return result;
}

Dictionary calc_dictionary(const axis::LegacyCalcFrame& frame) {
    PartArrays arrays(frame.bone_count);
    for (int i = 0; i < frame.bone_count; ++i) {
        const axis::LegacyCalcBone& b = frame.bones[size_t(i)];
        const glm::vec4 xyzw = b.quat_xyzw();
        arrays.set(i, xyzw, xyzw, b.gyro, b.accel, b.velocity, b.position, 0);
    }
    Dictionary result;
    result["frame_index"] = int64_t(frame.frame_index);
    arrays.store(result);
    return result;
}

} // namespace axis_godot
