#include "calibration.h"

namespace axis {

void Calibration::to_floats(std::vector<float>& out) const {
    out.clear();
    out.reserve(2 + kBoneCount * 4 + 4 + target_local.size() * 10);
    out.push_back(1);
    out.push_back(float(kBoneCount));
    for (const glm::quat& q : source_global) {
        out.insert(out.end(), {q.x, q.y, q.z, q.w});
    }
    out.insert(out.end(), {source_hips.x, source_hips.y, source_hips.z});
    out.push_back(float(target_local.size()));
    for (const BoneTransform& t : target_local) {
        out.insert(out.end(), {t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w, t.position.x,
                               t.position.y, t.position.z, t.scale.x, t.scale.y, t.scale.z});
    }
}

bool Calibration::from_floats(const float* d, size_t n, std::string* error) {
    auto fail = [&](const char* what) {
        if (error) {
            *error = std::string("calibration data: ") + what;
        }
        return false;
    };
    const size_t head = 2 + kBoneCount * 4 + 4;
    if (n < head) {
        return fail("too short");
    }
    if (d[0] != 1) {
        return fail("unknown version");
    }
    if (d[1] != float(kBoneCount)) {
        return fail("wrong source bone count");
    }
    float tc = d[head - 1];
    if (!(tc >= 0) || tc > 1e6f || tc != float(size_t(tc))) {
        return fail("bad target bone count");
    }
    size_t targets = size_t(tc);
    if (n != head + targets * 10) {
        return fail("length does not match the target bone count");
    }
    Calibration c;
    const float* p = d + 2;
    for (auto& q : c.source_global) {
        q = glm::quat(p[3], p[0], p[1], p[2]);
        p += 4;
    }
    c.source_hips = glm::vec3(p[0], p[1], p[2]);
    p += 4;
    c.target_local.resize(targets);
    for (auto& t : c.target_local) {
        t.rotation = glm::quat(p[3], p[0], p[1], p[2]);
        t.position = glm::vec3(p[4], p[5], p[6]);
        t.scale = glm::vec3(p[7], p[8], p[9]);
        p += 10;
    }
    *this = std::move(c);
    return true;
}

} // namespace axis
