#include "bvh_export.h"

#include "core/protocol/bone_table.h"
#include "core/retarget/axis_space.h"

#include <cmath>

namespace axis {

namespace {

bool finite(const glm::quat& q) {
    return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

float nearest_turn(float angle, float reference) {
    return angle + 360.0f * std::round((reference - angle) / 360.0f);
}

glm::vec3 unwrap(glm::vec3 e, const glm::vec3& previous) {
    for (int i = 0; i < 3; ++i) {
        e[i] = nearest_turn(e[i], previous[i]);
    }
    return e;
}

} // namespace

glm::vec3 continuous_euler(const glm::vec3& e, const glm::vec3& previous) {
    // Every Tait-Bryan triple (a, b, c) has the twin (a + 180, 180 - b, c + 180) for the same rotation,
    // and each angle may move by whole turns: take the candidate nearest the previous frame, so that
    // curves in Blender / Axis Studio do not jump by 360 degrees or flip through the twin.
    glm::vec3 a = unwrap(e, previous);
    glm::vec3 b = unwrap(glm::vec3(e.x + 180.0f, 180.0f - e.y, e.z + 180.0f), previous);
    auto dist = [&](const glm::vec3& v) { return glm::dot(v - previous, v - previous); };
    return dist(b) < dist(a) ? b : a;
}

std::string BvhExportReport::describe() const {
    std::string s = std::to_string(frames) + " frames (" + std::to_string(filled) + " missing filled)";
    if (breaks > 0) {
        s += ", " + std::to_string(segments()) + " segments (";
        for (size_t i = 0; i < listed_breaks.size(); ++i) {
            const BvhBreak& b = listed_breaks[i];
            s += (i > 0 ? "; " : "") + std::string("frame_index ") + std::to_string(b.from) + " -> " +
                 std::to_string(b.to) + " at frame " + std::to_string(b.frame);
        }
        if (breaks > listed_breaks.size()) {
            s += "; " + std::to_string(breaks - listed_breaks.size()) + " more";
        }
        s += ")";
    }
    if (held_values > 0) {
        s += ", " + std::to_string(held_values) + " non-finite values held (" + std::to_string(held_frames) +
             (held_frames == 1 ? " frame)" : " frames)");
    }
    if (repeated > 0) {
        s += ", " + std::to_string(repeated) + " repeated frame_index skipped";
    }
    return s;
}

BvhFile source_bvh_hierarchy(const SourceSkeleton& skeleton) {
    const BoneTable& table = bone_table(skeleton.kind);
    BvhFile out;
    const std::vector<BvhChannel> channels = axis_joint_channels(true, skeleton.order);
    for (int b = 0; b < kBoneCount; ++b) {
        BvhJoint j;
        j.name = std::string(table.names[size_t(b)]);
        j.parent = skeleton.parents[size_t(b)];
        j.offset = godot_to_axis_position(skeleton.rest_offsets[size_t(b)]);
        j.channels = channels;
        out.joints.push_back(std::move(j));
    }
    return out;
}

bool target_bvh_hierarchy(const TargetSkeleton& skeleton, const std::vector<bool>& with_position,
                          BvhFile& out, std::string* error) {
    const int bones = skeleton.size();
    int roots = 0;
    for (int b = 0; b < bones; ++b) {
        roots += skeleton.parents[size_t(b)] < 0;
    }
    if (bones == 0 || roots != 1) {
        if (error) {
            *error =
                "BVH needs a rig with exactly one root bone (this one has " + std::to_string(roots) + ")";
        }
        return false;
    }
    out = BvhFile{};
    for (int b = 0; b < bones; ++b) {
        BvhJoint j;
        j.name = skeleton.names[size_t(b)];
        j.parent = skeleton.parents[size_t(b)];
        j.offset = godot_to_axis_position(skeleton.rests[size_t(b)].position);
        const bool six = j.parent < 0 || (size_t(b) < with_position.size() && with_position[size_t(b)]);
        j.channels = axis_joint_channels(six, kDefaultRotationOrder);
        out.joints.push_back(std::move(j));
    }
    return true;
}

bool BvhExport::begin(BvhOutput& out, const BvhFile& file, RotationOrder order, std::string* error) {
    *this = BvhExport{};
    order_ = order;
    const size_t joints = file.joints.size();
    six_.resize(joints);
    rotation_.assign(joints, glm::quat(1, 0, 0, 0));
    euler_.assign(joints, glm::vec3(0));
    row_.clear();
    for (size_t j = 0; j < joints; ++j) {
        const BvhJoint& joint = file.joints[j];
        six_[j] = joint.channels.size() == 6;
        if (six_[j]) {
            // Until a finite position comes, a held position is the joint's offset.
            row_.insert(row_.end(), {joint.offset.x, joint.offset.y, joint.offset.z});
        }
        row_.insert(row_.end(), {0.0f, 0.0f, 0.0f});
    }
    ok_ = writer_.begin(out, file);
    if (!ok_ && error) {
        *error = "cannot write the BVH hierarchy";
    }
    return ok_;
}

bool BvhExport::write_row() {
    ok_ = ok_ && writer_.add_row(row_.data());
    ++report_.frames;
    position_ += 1;
    return ok_;
}

bool BvhExport::add(uint32_t frame_index, double receive_time_s, const glm::quat* rotations,
                    const glm::vec3* positions) {
    if (!ok_) {
        return false;
    }
    const bool first = !sequence_.started();
    switch (sequence_.step(frame_index)) {
    case FrameStep::Repeat:
        ++report_.repeated;
        return true;
    case FrameStep::First:
        position_ = 0;
        break;
    case FrameStep::Break:
        if (report_.listed_breaks.size() < BvhExportReport::kListedBreaks) {
            report_.listed_breaks.push_back(BvhBreak{report_.frames, sequence_.previous(), frame_index});
        }
        ++report_.breaks;
        fit_.new_session();
        position_ = 0;
        break;
    case FrameStep::Next:
        // The pose before the gap, once per missing frame: the file keeps the stream's timing.
        for (uint32_t k = 0; k < sequence_.missing() && ok_; ++k) {
            write_row();
            ++report_.filled;
        }
        break;
    }
    fit_.add(position_, receive_time_s);
    uint64_t held = 0;
    size_t c = 0;
    for (size_t j = 0; j < six_.size(); ++j) {
        if (six_[j]) {
            const glm::vec3 p = godot_to_axis_position(positions[j]);
            for (int k = 0; k < 3; ++k, ++c) {
                if (std::isfinite(p[k])) {
                    row_[c] = p[k];
                } else {
                    ++held; // row_[c] still holds the last finite value
                }
            }
        }
        if (finite(rotations[j])) {
            rotation_[j] = rotations[j];
        } else {
            held += 3; // one angle alone is no rotation: the joint's whole last rotation
        }
        glm::vec3 e = quat_to_euler(godot_to_axis_rotation(rotation_[j]), order_);
        if (!first) {
            e = continuous_euler(e, euler_[j]);
        }
        if (finite(e)) {
            euler_[j] = e;
        }
        row_[c++] = euler_[j].x;
        row_[c++] = euler_[j].y;
        row_[c++] = euler_[j].z;
    }
    if (held > 0) {
        report_.held_values += held;
        ++report_.held_frames;
    }
    return write_row();
}

bool BvhExport::finish(double frame_time_s, double fallback_s, std::string* error) {
    const double fitted = fit_.period();
    if (frame_time_s > 0) {
        report_.frame_time = frame_time_s;
        report_.frame_time_source = BvhExportReport::FrameTime::Given;
    } else if (fitted > 0) {
        report_.frame_time = fitted;
        report_.frame_time_source = BvhExportReport::FrameTime::Fitted;
    } else {
        report_.frame_time = fallback_s;
        report_.frame_time_source = BvhExportReport::FrameTime::Fallback;
    }
    ok_ = ok_ && writer_.finish(report_.frame_time);
    if (!ok_ && error && error->empty()) {
        *error = "cannot write the BVH motion";
    }
    return ok_;
}

} // namespace axis
