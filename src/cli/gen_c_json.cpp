#include "gen_c_json.h"

#include "frame_json.h"

#include "core/protocol/bone_table.h"

namespace axis::cli {

void append_gen_c_json(const GenCSections& s, std::string& out) {
    if (s.damaged) {
        out += ",\"sections_damaged\":true";
        return;
    }
    const BoneTable& table = bone_table(SkeletonKind::AxisStudio);
    auto joint = [&](uint32_t studio_bone) {
        const int j = studio_bone_joint(studio_bone);
        if (j < 0) {
            out += "null";
        } else {
            append_json_string(table.names[size_t(j)], out);
        }
    };
    auto floats = [&out](const float* v, int n) {
        out += '[';
        for (int i = 0; i < n; ++i) {
            out += i ? "," : "";
            append_json_float(v[i], out);
        }
        out += ']';
    };
    out += ",\"rigid_bodies\":[";
    for (uint32_t i = 0; i < s.rigid_count; ++i) {
        const RigidBody& b = s.rigid[i];
        out += i ? ",{\"id\":" : "{\"id\":";
        out += std::to_string(b.id);
        out += ",\"status\":" + std::to_string(b.status);
        out += ",\"studio_bone\":" + std::to_string(b.studio_bone);
        out += ",\"joint\":";
        joint(b.studio_bone);
        const float pos[3] = {b.position.x, b.position.y, b.position.z};
        const float rot[4] = {b.rotation.x, b.rotation.y, b.rotation.z, b.rotation.w};
        out += ",\"position\":";
        floats(pos, 3);
        out += ",\"rotation_xyzw\":";
        floats(rot, 4);
        out += '}';
    }
    out += ']';
    if (s.rigid_total > s.rigid_count) {
        out += ",\"rigid_bodies_total\":" + std::to_string(s.rigid_total);
    }
    if (!s.has_grounding) {
        return;
    }
    // Studio bone ids as sent, and the joints they name (ids without a joint are left out there).
    out += ",\"grounding\":{\"grounded\":[";
    std::string names;
    for (uint32_t bone = 0; bone < 256; ++bone) {
        if (s.grounded(bone)) {
            out += out.back() == '[' ? "" : ",";
            out += std::to_string(bone);
            const int j = studio_bone_joint(bone);
            if (j >= 0) {
                names += names.empty() ? "" : ",";
                append_json_string(table.names[size_t(j)], names);
            }
        }
    }
    out += "],\"grounded_joints\":[" + names;
    out += "],\"points\":[";
    for (uint32_t i = 0; i < s.point_count; ++i) {
        const GroundablePoint& g = s.points[i];
        out += i ? ",{\"joint\":" : "{\"joint\":";
        joint(g.studio_bone);
        out += ",\"lowest_index\":" + std::to_string(g.lowest_index) + ",\"values\":";
        floats(g.values.data(), int(g.values.size()));
        out += '}';
    }
    out += "]}";
}

} // namespace axis::cli
