#include "axis_mocap_xr_publisher.h"

#include "godot_conversions.h"
#include "string_names.h"

#include <godot_cpp/classes/skeleton_profile_humanoid.hpp>
#include <godot_cpp/classes/xr_pose.hpp>
#include <godot_cpp/classes/xr_positional_tracker.hpp>
#include <godot_cpp/classes/xr_server.hpp>
#include <godot_cpp/variant/utility_functions.hpp>

using namespace godot;
using axis_godot::to_glm;
using axis_godot::to_godot;

// The core's joint numbering is Godot's (xr_joint.h says so; this is where it is checked).
static_assert(axis::kXrBodyJointCount == XRBodyTracker::JOINT_MAX);
static_assert(axis::kXrHandJointCount == XRHandTracker::HAND_JOINT_MAX);
static_assert(int(axis::xr_joint::HeadTip) == int(XRBodyTracker::JOINT_HEAD_TIP));
static_assert(int(axis::xr_joint::RightToes) == int(XRBodyTracker::JOINT_RIGHT_TOES));
static_assert(int(axis::xr_joint::LeftHand) == int(XRBodyTracker::JOINT_LEFT_HAND));
static_assert(int(axis::xr_joint::RightHand) == int(XRBodyTracker::JOINT_RIGHT_HAND));
static_assert(axis::xr_body_joint_of_hand(axis::XrSide::Left, axis::xr_hand_joint::IndexMetacarpal) ==
              XRBodyTracker::JOINT_LEFT_INDEX_FINGER_METACARPAL);
static_assert(axis::xr_body_joint_of_hand(axis::XrSide::Right, XRHandTracker::HAND_JOINT_PINKY_FINGER_TIP) ==
              XRBodyTracker::JOINT_RIGHT_PINKY_FINGER_TIP);
static_assert(int(axis::kXrOrientationValid) == XRBodyTracker::JOINT_FLAG_ORIENTATION_VALID &&
              int(axis::kXrPositionTracked) == XRBodyTracker::JOINT_FLAG_POSITION_TRACKED &&
              int(axis::kXrPositionTracked) == XRHandTracker::HAND_JOINT_FLAG_POSITION_TRACKED);

namespace {

// Global rotations of SkeletonProfileHumanoid's reference pose: the convention XRBodyModifier3D
// and XRHandModifier3D expect of the joints. Read from the engine, not copied, once.
const std::array<glm::quat, axis::kXrBodyJointCount>& humanoid_reference() {
    static const std::array<glm::quat, axis::kXrBodyJointCount> reference = [] {
        std::array<glm::quat, axis::kXrBodyJointCount> out;
        out.fill(glm::quat(1, 0, 0, 0));
        Ref<SkeletonProfileHumanoid> profile;
        profile.instantiate();
        const int count = profile->get_bone_size();
        std::vector<Quaternion> global(static_cast<size_t>(count));
        std::vector<bool> done(static_cast<size_t>(count), false);
        // Parents first, whatever order the profile lists them in.
        for (int pass = 0; pass < count; ++pass) {
            bool progress = false;
            for (int b = 0; b < count; ++b) {
                if (done[size_t(b)]) {
                    continue;
                }
                const Quaternion local = profile->get_reference_pose(b).basis.get_rotation_quaternion();
                const int parent = profile->find_bone(profile->get_bone_parent(b));
                if (parent < 0) {
                    global[size_t(b)] = local;
                } else if (done[size_t(parent)]) {
                    global[size_t(b)] = global[size_t(parent)] * local;
                } else {
                    continue;
                }
                done[size_t(b)] = true;
                progress = true;
            }
            if (!progress) {
                break;
            }
        }
        for (int j = 0; j < axis::kXrBodyJointCount; ++j) {
            const std::string_view name = axis::xr_joint_bone_name(axis::XrBodyMap::reference_joint(j));
            const int b = profile->find_bone(StringName(axis_godot::to_godot(name)));
            if (b < 0 || !done[size_t(b)]) {
                UtilityFunctions::push_warning("AxisMocapReceiver: SkeletonProfileHumanoid has no bone ",
                                               axis_godot::to_godot(name), "; its XR joint keeps identity.");
                continue;
            }
            out[size_t(j)] = glm::normalize(to_glm(global[size_t(b)]));
        }
        return out;
    }();
    return reference;
}

StringName unused_name(const String& p_base) {
    XRServer* server = XRServer::get_singleton();
    String name = p_base;
    for (int n = 2; server->get_tracker(name).is_valid(); ++n) {
        name = p_base + String("_") + String::num_int64(n);
    }
    return name;
}

} // namespace

AxisMocapXrPublisher::AxisMocapXrPublisher() = default;

AxisMocapXrPublisher::~AxisMocapXrPublisher() {
    remove_all();
}

AxisMocapXrPublisher::Avatar* AxisMocapXrPublisher::find(uint32_t p_avatar) {
    for (Avatar& a : avatars) {
        if (a.index == p_avatar && a.body.is_valid()) {
            return &a;
        }
    }
    return nullptr;
}

const AxisMocapXrPublisher::Avatar* AxisMocapXrPublisher::find(uint32_t p_avatar) const {
    return const_cast<AxisMocapXrPublisher*>(this)->find(p_avatar);
}

void AxisMocapXrPublisher::add_avatar(uint32_t p_avatar, const String& p_name) {
    XRServer* server = XRServer::get_singleton();
    if (server == nullptr || find(p_avatar) != nullptr) {
        return;
    }
    Avatar* slot = nullptr;
    for (Avatar& a : avatars) {
        if (a.body.is_null()) {
            slot = &a; // reuse a removed avatar's entry
            break;
        }
    }
    if (slot == nullptr) {
        avatars.emplace_back();
        slot = &avatars.back();
    }
    *slot = Avatar();
    slot->index = p_avatar;
    const String label = p_name.is_empty() ? String("avatar") + String::num_int64(p_avatar) : p_name;
    const StringName body_name = unused_name(prefix + String("/") + label);

    slot->body.instantiate();
    slot->body->set_tracker_name(body_name);
    slot->body->set_tracker_desc(String("Axis Studio performer ") + label);
    slot->body->set_body_flags(XRBodyTracker::BODY_FLAG_UPPER_BODY_SUPPORTED |
                               XRBodyTracker::BODY_FLAG_LOWER_BODY_SUPPORTED |
                               XRBodyTracker::BODY_FLAG_HANDS_SUPPORTED);
    slot->body->set_has_tracking_data(false);
    static const char* const hand_suffix[2] = {"/left_hand", "/right_hand"};
    for (int h = 0; h < 2; ++h) {
        Ref<XRHandTracker>& hand = slot->hands[h];
        hand.instantiate();
        hand->set_tracker_name(unused_name(String(body_name) + String(hand_suffix[h])));
        hand->set_tracker_desc(String("Axis Studio performer ") + label +
                               String(h == 0 ? " left hand" : " right hand"));
        hand->set_tracker_hand(h == 0 ? XRPositionalTracker::TRACKER_HAND_LEFT
                                      : XRPositionalTracker::TRACKER_HAND_RIGHT);
        hand->set_hand_tracking_source(XRHandTracker::HAND_TRACKING_SOURCE_NOT_TRACKED);
        hand->set_has_tracking_data(false);
    }
    server->add_tracker(slot->body);
    server->add_tracker(slot->hands[0]);
    server->add_tracker(slot->hands[1]);
}

void AxisMocapXrPublisher::remove_avatar(uint32_t p_avatar) {
    Avatar* a = find(p_avatar);
    if (a == nullptr) {
        return;
    }
    XRServer* server = XRServer::get_singleton();
    if (server != nullptr) {
        server->remove_tracker(a->body);
        server->remove_tracker(a->hands[0]);
        server->remove_tracker(a->hands[1]);
    }
    *a = Avatar();
}

void AxisMocapXrPublisher::remove_all() {
    for (Avatar& a : avatars) {
        if (a.body.is_valid()) {
            remove_avatar(a.index);
        }
    }
}

String AxisMocapXrPublisher::tracker_name(uint32_t p_avatar, Tracker p_tracker) const {
    const Avatar* a = find(p_avatar);
    if (a == nullptr) {
        return String();
    }
    if (p_tracker == TRACKER_BODY) {
        return a->body->get_tracker_name();
    }
    return a->hands[p_tracker == TRACKER_RIGHT_HAND ? 1 : 0]->get_tracker_name();
}

bool AxisMocapXrPublisher::set_skeleton(const axis::SourceSkeleton& p_skeleton, uint64_t p_revision) {
    if (avatars.empty()) {
        return false;
    }
    if (map_revision != p_revision) {
        map_revision = p_revision;
        std::string error;
        map_ok = map.setup(p_skeleton, humanoid_reference(), &error);
        if (!map_ok) {
            UtilityFunctions::push_warning("AxisMocapReceiver: ", to_godot(error));
        }
    }
    return map_ok;
}

int64_t AxisMocapXrPublisher::slot_avatar(size_t p_slot) const {
    if (p_slot >= avatars.size() || avatars[p_slot].body.is_null()) {
        return -1;
    }
    return avatars[p_slot].index;
}

void AxisMocapXrPublisher::set_tracking(Avatar& p_avatar, bool p_tracking) {
    if (p_avatar.tracking == p_tracking) {
        return;
    }
    p_avatar.tracking = p_tracking;
    p_avatar.body->set_has_tracking_data(p_tracking);
    for (Ref<XRHandTracker>& hand : p_avatar.hands) {
        hand->set_has_tracking_data(p_tracking);
        hand->set_hand_tracking_source(p_tracking ? XRHandTracker::HAND_TRACKING_SOURCE_UNOBSTRUCTED
                                                  : XRHandTracker::HAND_TRACKING_SOURCE_NOT_TRACKED);
    }
    if (!p_tracking) {
        p_avatar.body->invalidate_pose(AXIS_NAME(default_pose));
        p_avatar.hands[0]->invalidate_pose(AXIS_NAME(default_pose));
        p_avatar.hands[1]->invalidate_pose(AXIS_NAME(default_pose));
    }
}

void AxisMocapXrPublisher::publish(Avatar& p_avatar, const axis::SourcePose& p_pose) {
    map.convert(p_pose, joints);
    auto transform = [&](int j) {
        return Transform3D(Basis(to_godot(joints.rotation[size_t(j)])), to_godot(joints.position[size_t(j)]));
    };
    XRBodyTracker* body = p_avatar.body.ptr();
    for (int j = 0; j < axis::kXrBodyJointCount; ++j) {
        body->set_joint_transform(XRBodyTracker::Joint(j), transform(j));
        body->set_joint_flags(XRBodyTracker::Joint(j),
                              BitField<XRBodyTracker::JointFlags>(joints.flags[size_t(j)]));
    }
    for (int h = 0; h < 2; ++h) {
        XRHandTracker* hand = p_avatar.hands[h].ptr();
        const axis::XrSide side = h == 0 ? axis::XrSide::Left : axis::XrSide::Right;
        for (int k = 0; k < axis::kXrHandJointCount; ++k) {
            const int j = axis::xr_body_joint_of_hand(side, k);
            hand->set_hand_joint_transform(XRHandTracker::HandJoint(k), transform(j));
            hand->set_hand_joint_flags(XRHandTracker::HandJoint(k),
                                       BitField<XRHandTracker::HandJointFlags>(joints.flags[size_t(j)]));
        }
    }
    set_tracking(p_avatar, true);
    // XRNode3D follows the "default" pose: the root for the body (the hips on the floor), the palm
    // for a hand, as OpenXR hand tracking does.
    body->set_pose(AXIS_NAME(default_pose), transform(axis::xr_joint::Root), Vector3(), Vector3(),
                   XRPose::XR_TRACKING_CONFIDENCE_HIGH);
    for (int h = 0; h < 2; ++h) {
        const axis::XrSide side = h == 0 ? axis::XrSide::Left : axis::XrSide::Right;
        p_avatar.hands[h]->set_pose(AXIS_NAME(default_pose),
                                    transform(axis::xr_body_joint_of_hand(side, axis::xr_hand_joint::Palm)),
                                    Vector3(), Vector3(), XRPose::XR_TRACKING_CONFIDENCE_HIGH);
    }
}

void AxisMocapXrPublisher::update(size_t p_slot, const axis::PerformerFrame* p_frame, int64_t p_now_ns,
                                  double p_stale_seconds) {
    if (p_slot >= avatars.size() || avatars[p_slot].body.is_null() || !map_ok) {
        return;
    }
    Avatar& a = avatars[p_slot];
    if (p_frame == nullptr || double(p_now_ns - p_frame->receive_ns) * 1e-9 > p_stale_seconds) {
        set_tracking(a, false);
        return;
    }
    // The frame is already posed (once, on the receive thread): no FK of its own here.
    if (p_frame->sequence != a.sequence || !a.tracking) {
        a.sequence = p_frame->sequence;
        publish(a, p_frame->pose);
    }
}
