#include "retargeter.h"

#include "bone_mask.h"

#include <cmath>
#include <glm/gtc/constants.hpp>

namespace axis {

namespace {

bool ieq(const std::string& a, const char* b) {
    size_t i = 0;
    for (; i < a.size() && b[i]; ++i) {
        char x = a[i] >= 'A' && a[i] <= 'Z' ? char(a[i] - 'A' + 'a') : a[i];
        if (x != b[i]) {
            return false;
        }
    }
    return i == a.size() && !b[i];
}

// Reflection through the YZ plane (x -> -x) applied to a rotation: the left/right mirror.
glm::quat mirror_rotation(const glm::quat& q) {
    return glm::quat(q.w, q.x, -q.y, -q.z);
}

} // namespace

bool Retargeter::setup(const SourceSkeleton& source, const TargetSkeleton& target, const BoneMapping& mapping,
                       std::string* error) {
    std::vector<int> order;
    if (!target.processing_order(order, error)) {
        return false;
    }
    std::vector<int> driver(size_t(target.size()), -1);
    for (int s = 0; s < kBoneCount; ++s) {
        int t = mapping.target[size_t(s)];
        if (t < -1 || t >= target.size()) {
            if (error) {
                *error = "mapping: source bone " + std::to_string(s) + " maps outside the target";
            }
            return false;
        }
        if (t >= 0) {
            if (driver[size_t(t)] >= 0) {
                if (error) {
                    *error = "mapping: target bone " + target.names[size_t(t)] + " is mapped twice";
                }
                return false;
            }
            driver[size_t(t)] = s;
        }
    }
    source_ = source;
    target_ = target;
    mapping_ = mapping;
    order_ = std::move(order);
    driver_ = std::move(driver);
    hips_target_ = mapping.target[0];
    root_bone_ = -1;
    if (hips_target_ >= 0) {
        for (int p = target.parents[size_t(hips_target_)]; p >= 0; p = target.parents[size_t(p)]) {
            if (ieq(target.names[size_t(p)], "root")) {
                root_bone_ = p;
                break;
            }
        }
    }
    for (int i = 0; i < kBoneCount; ++i) {
        mirror_[size_t(i)] = mirror_bone(source.kind, i);
    }
    reference_.resize(target.size());
    rest_.resize(target.size());
    rest_.local = target.rests;
    forward_kinematics(target_, order_, rest_);
    rig_frame_ =
        detect_rig_frame(target_, rest_, mapping_, source_.kind, model_transform_, settings_.rig_frame);
    t_pose_ = automatic_t_pose(source_, target_, order_, rest_, mapping_, rig_frame_);
    refresh_given_reads();
    reset_calibration();
    return true;
}

void Retargeter::set_settings(const RetargetSettings& settings) {
    settings_ = settings;
    refresh_given_reads(); // masks and root motion decide what is driven
    refresh_frame();
}

void Retargeter::refresh_given_reads() {
    given_reads_.assign(size_t(target_.size()), kGivenNothing);
    for (int j = 0; j < target_.size(); ++j) {
        if (!drives_rotation(j)) {
            continue; // an undriven bone keeps its given local transform, whatever its parents
        }
        // Its global rotation (and, for Hips and root, position) is computed, not composed: its
        // local result is relative to its ancestors, which is what must be read of them.
        const bool position = drives_position(j);
        for (int a = target_.parents[size_t(j)]; a >= 0; a = target_.parents[size_t(a)]) {
            uint8_t need = position ? kGivenTransform : kGivenRotation;
            if (drives_rotation(a)) {
                need &= kGivenPositionScale; // its rotation is computed, not read
            }
            given_reads_[size_t(a)] |= need;
        }
    }
}

bool Retargeter::reads_given(UndrivenBones undriven) const {
    if (undriven == UndrivenBones::Reference) {
        return false;
    }
    for (uint8_t read : given_reads_) {
        if (read != kGivenNothing) {
            return true;
        }
    }
    return false;
}

void Retargeter::set_model_transform(const BoneTransform& skeleton_to_model) {
    model_transform_ = skeleton_to_model;
    refresh_frame();
}

void Retargeter::refresh_frame() {
    rig_frame_ =
        detect_rig_frame(target_, rest_, mapping_, source_.kind, model_transform_, settings_.rig_frame);
    // The automatic T-pose is measured in the character's frame: it follows the rig frame.
    t_pose_ = automatic_t_pose(source_, target_, order_, rest_, mapping_, rig_frame_);
    if (!calibrated_target_) {
        calibration_.target_local = default_reference();
    }
    refresh_reference();
}

bool Retargeter::automatic_default() const {
    switch (settings_.reference) {
    case ReferencePose::Rest:
        return false;
    case ReferencePose::Automatic:
        return true;
    case ReferencePose::Auto:
        break;
    }
    return !t_pose_.rest_is_t_pose;
}

const std::vector<BoneTransform>& Retargeter::default_reference() const {
    return automatic_default() && t_pose_.local.size() == target_.rests.size() ? t_pose_.local
                                                                               : target_.rests;
}

std::string Retargeter::reference_description() const {
    if (calibrated_target_) {
        return "calibrated";
    }
    const bool chosen = settings_.reference != ReferencePose::Auto;
    const std::string why = std::string(chosen ? "chosen; " : "") + "rest is " + t_pose_.rest_shape;
    return (automatic_default() ? "automatic T-pose (" : "rest (") + why + ")";
}

void Retargeter::reset_calibration() {
    calibration_ = Calibration{};
    calibration_.source_hips = source_.rest_offsets[0];
    calibrated_target_ = false;
    calibration_.target_local = default_reference();
    refresh_reference();
}

void Retargeter::calibrate(const SourcePose& source, const TargetPose& target) {
    calibration_.source_global = source.global_rotation;
    calibration_.source_hips = source.global_position[0];
    if (int(target.local.size()) == target_.size()) {
        calibration_.target_local = target.local;
        calibrated_target_ = true;
    }
    refresh_reference();
}

void Retargeter::calibrate_performer(const SourcePose& source, const TargetPose& rig_now) {
    bool at_rest = int(rig_now.local.size()) == target_.size();
    for (size_t j = 0; at_rest && j < rig_now.local.size(); ++j) {
        const BoneTransform &a = rig_now.local[j], &b = target_.rests[j];
        at_rest = std::fabs(glm::dot(a.rotation, b.rotation)) > 1 - 1e-6f &&
                  glm::length(a.position - b.position) <= 1e-5f * (1 + glm::length(b.position));
    }
    if (!at_rest) {
        calibrate(source, rig_now);
        return;
    }
    calibration_.source_global = source.global_rotation;
    calibration_.source_hips = source.global_position[0];
    refresh_reference();
}

void Retargeter::calibrate_target(const TargetPose& target) {
    if (int(target.local.size()) == target_.size()) {
        calibration_.target_local = target.local;
        calibrated_target_ = true;
        refresh_reference();
    }
}

bool Retargeter::set_calibration(const Calibration& calibration, std::string* error, bool with_target) {
    if (calibration.target_local.empty()) {
        with_target = false; // the performer's part only (calibrate_performer on a rig at rest)
    } else if (int(calibration.target_local.size()) != target_.size()) {
        if (error) {
            *error = "calibration is for a skeleton with " + std::to_string(calibration.target_local.size()) +
                     " bones, the target has " + std::to_string(target_.size());
        }
        return false;
    }
    calibration_ = calibration;
    calibrated_target_ = with_target;
    if (!with_target) {
        calibration_.target_local = default_reference();
    }
    refresh_reference();
    return true;
}

void Retargeter::refresh_reference() {
    reference_.local = calibration_.target_local;
    forward_kinematics(target_, order_, reference_);
    for (int i = 0; i < kBoneCount; ++i) {
        source_reference_inverse_[size_t(i)] =
            glm::inverse(glm::normalize(calibration_.source_global[size_t(i)]));
    }
    facing_ = rig_frame_.rotation *
              glm::angleAxis(glm::radians(settings_.target_facing_yaw_degrees), glm::vec3(0, 1, 0));
    driven_reference_.assign(size_t(target_.size()), glm::quat(1, 0, 0, 0));
    for (int j = 0; j < target_.size(); ++j) {
        const int s = driver_[size_t(j)];
        if (s >= 0) {
            driven_reference_[size_t(j)] = source_reference_inverse_[size_t(s)] * glm::conjugate(facing_) *
                                           reference_.global[size_t(j)].rotation;
        }
    }
    // Units per metre: the rig's Hips height (along its up, in skeleton units) over the performer's.
    hips_scale_ = 1 / rig_frame_.metres_per_unit;
    if (hips_target_ >= 0 && calibration_.source_hips.y > 1e-6f) {
        float t = glm::dot(rig_frame_.up(), reference_.global[size_t(hips_target_)].position);
        if (t > 1e-6f) {
            hips_scale_ = t / calibration_.source_hips.y;
        }
    }
}

bool Retargeter::drives_rotation(int b) const {
    if (b < 0 || b >= int(driver_.size())) {
        return false;
    }
    const int s = driver_[size_t(b)];
    return (s >= 0 && (bone_group(s) & settings_.enabled_groups)) ||
           (settings_.root_motion && b == root_bone_ && hips_target_ >= 0);
}

bool Retargeter::drives_position(int b) const {
    return b >= 0 && (b == hips_target_ || (settings_.root_motion && b == root_bone_));
}

void Retargeter::retarget(const SourcePose& source, TargetPose& out, UndrivenBones undriven) const {
    const RetargetSettings& st = settings_;
    // Character frame -> skeleton space, with the user's yaw about the character's up on top.
    const glm::quat& facing = facing_;
    const glm::quat facing_inv = glm::conjugate(facing);
    const float units_per_metre = 1 / rig_frame_.metres_per_unit;

    // World-space delta of source bone s against the reference, in the performer's frame.
    auto performer_delta = [&](int s) {
        int m = st.mirror ? mirror_[size_t(s)] : s;
        glm::quat d = source.global_rotation[size_t(m)] * source_reference_inverse_[size_t(m)];
        if (st.mirror) {
            d = mirror_rotation(d);
        }
        return d;
    };
    // ... and in the rig's skeleton space.
    auto delta = [&](int s) { return facing * performer_delta(s) * facing_inv; };

    // Hips motion from the reference position, in the character's frame, skeleton units.
    glm::vec3 hips_motion = source.global_position[0] - calibration_.source_hips;
    if (st.mirror) {
        hips_motion.x = -hips_motion.x;
    }
    switch (st.hips_translation) {
    case HipsTranslation::Off:
        hips_motion = glm::vec3(0);
        break;
    case HipsTranslation::On:
        hips_motion *= units_per_metre;
        break;
    case HipsTranslation::Scaled:
        hips_motion *= hips_scale_;
        break;
    }
    hips_motion *= st.hips_motion_scale;
    if (st.lock_horizontal) {
        hips_motion.x = hips_motion.z = 0;
    }
    if (st.lock_vertical) {
        hips_motion.y = 0;
    }
    const glm::vec3 floor = facing * glm::vec3(0, st.floor_offset * units_per_metre, 0);
    const glm::vec3 horizontal = facing * glm::vec3(hips_motion.x, 0, hips_motion.z);
    hips_motion = facing * hips_motion;
    const bool root_motion = st.root_motion && root_bone_ >= 0 && hips_target_ >= 0;
    const bool keep_given = undriven == UndrivenBones::Given;

    for (int j : order_) {
        const int p = target_.parents[size_t(j)];
        BoneTransform& local = out.local[size_t(j)];
        const BoneTransform& ref_local = keep_given ? local : reference_.local[size_t(j)];
        BoneTransform& global = out.global[size_t(j)];
        static const BoneTransform identity;
        const BoneTransform& parent = p < 0 ? identity : out.global[size_t(p)];

        int s = driver_[size_t(j)];
        if (s >= 0 && !(bone_group(s) & st.enabled_groups)) {
            s = -1;
        }
        const bool is_root = root_motion && j == root_bone_;
        if (s < 0 && !is_root) {
            if (!keep_given) {
                local = ref_local;
            }
            global = compose(parent, local);
            continue;
        }

        if (is_root) {
            // Facing: the yaw of the Hips delta about the character's up, measured on its forward.
            glm::vec3 f = performer_delta(0) * glm::vec3(0, 0, 1);
            float yaw = std::atan2(f.x, f.z);
            global.rotation =
                glm::angleAxis(yaw, facing * glm::vec3(0, 1, 0)) * reference_.global[size_t(j)].rotation;
            global.position = reference_.global[size_t(j)].position + horizontal;
        } else {
            global.rotation = st.mirror
                                  ? delta(s) * reference_.global[size_t(j)].rotation
                                  : facing * source.global_rotation[size_t(s)] * driven_reference_[size_t(j)];
            if (j == hips_target_) {
                global.position = reference_.global[size_t(j)].position + hips_motion + floor;
            } else {
                // Only the rotation is driven: the local position stays, the global one follows.
                global.position =
                    compose_position(parent.rotation, parent.position, parent.scale, ref_local.position);
                local.position = ref_local.position;
            }
        }
        const glm::quat parent_inv = glm::conjugate(parent.rotation);
        local.rotation = glm::normalize(parent_inv * global.rotation);
        if (is_root || j == hips_target_) {
            local.position = (parent_inv * (global.position - parent.position)) / parent.scale;
        }
        local.scale = ref_local.scale;
        global.scale = parent.scale * local.scale;
    }
}

} // namespace axis
