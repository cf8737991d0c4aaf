// The one place where core (GLM, std) values become Godot values and back.
#pragma once

#include "core/retarget/bone_transform.h"
#include "core/retarget/target_skeleton.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <godot_cpp/classes/skeleton3d.hpp>
#include <godot_cpp/variant/quaternion.hpp>
#include <godot_cpp/variant/string.hpp>
#include <godot_cpp/variant/transform3d.hpp>
#include <godot_cpp/variant/vector3.hpp>
#include <godot_cpp/variant/vector4.hpp>
#include <string>
#include <string_view>

namespace axis_godot {

inline godot::Vector3 to_godot(const glm::vec3& v) {
    return godot::Vector3(v.x, v.y, v.z);
}
inline godot::Quaternion to_godot(const glm::quat& q) {
    return godot::Quaternion(q.x, q.y, q.z, q.w);
}
inline godot::Vector4 to_godot(const glm::vec4& v) {
    return godot::Vector4(v.x, v.y, v.z, v.w);
}
inline glm::vec3 to_glm(const godot::Vector3& v) {
    return glm::vec3(v.x, v.y, v.z);
}
inline glm::quat to_glm(const godot::Quaternion& q) {
    return glm::quat(q.w, q.x, q.y, q.z);
}

inline godot::String to_godot(std::string_view text) {
    return godot::String::utf8(text.data(), int64_t(text.size()));
}
inline std::string to_std(const godot::String& text) {
    godot::CharString utf8 = text.utf8();
    return std::string(utf8.get_data(), size_t(utf8.length()));
}

inline godot::Transform3D to_godot(const axis::BoneTransform& t) {
    godot::Basis basis(to_godot(t.rotation));
    basis.scale_local(to_godot(t.scale));
    return godot::Transform3D(basis, to_godot(t.position));
}

inline axis::BoneTransform to_core(const godot::Transform3D& t) {
    axis::BoneTransform out;
    out.rotation = glm::normalize(to_glm(t.basis.get_rotation_quaternion()));
    out.position = to_glm(t.origin);
    out.scale = to_glm(t.basis.get_scale());
    return out;
}

// Names, parents and rests of a Skeleton3D, as the retargeter wants them.
axis::TargetSkeleton target_from_skeleton(const godot::Skeleton3D& skeleton);

// The skeleton's current local bone poses (what the retargeter calls the rig pose).
void pose_from_skeleton(const godot::Skeleton3D& skeleton, axis::TargetPose& out);
// Only the parts `reads` names per bone (axis::Retargeter::given_reads()); the rest of out.local
// keeps what it held. Every read is a call into the engine, and on a humanoid whose bones are all
// driven almost none is needed. out must already have the skeleton's bone count. Whether they
// moved is the RigDriver's question (core/live/rig_driver.h).
void pose_from_skeleton(const godot::Skeleton3D& skeleton, const std::vector<uint8_t>& reads,
                        axis::TargetPose& out);

} // namespace axis_godot
