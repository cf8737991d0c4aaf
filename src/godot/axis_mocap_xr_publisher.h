// AxisMocapXrPublisher: every avatar of one AxisMocapReceiver as an XRBodyTracker and two
// XRHandTrackers on the XRServer, for XRBodyModifier3D, XRHandModifier3D, XRNode3D and the tools
// built on them. Owned by the receiver, main thread only, and handed the frames it publishes: it
// knows no receiver. The joints come from axis::XrBodyMap; docs/xr_trackers.md has the conventions
// and the names.
#pragma once

#include "core/live/posed_frame.h"
#include "core/retarget/source_pose.h"
#include "core/retarget/source_skeleton.h"
#include "core/xr/xr_body_map.h"

#include <godot_cpp/classes/ref.hpp>
#include <godot_cpp/classes/xr_body_tracker.hpp>
#include <godot_cpp/classes/xr_hand_tracker.hpp>
#include <godot_cpp/variant/string.hpp>
#include <godot_cpp/variant/string_name.hpp>
#include <vector>

namespace godot {

class AxisMocapXrPublisher {
  public:
    enum Tracker { TRACKER_BODY, TRACKER_LEFT_HAND, TRACKER_RIGHT_HAND };

    AxisMocapXrPublisher();
    ~AxisMocapXrPublisher();

    // Trackers are named <prefix>/<avatar name>, <prefix>/<avatar name>/left_hand and .../right_hand;
    // a name another tracker already holds gets _2, _3, ... Takes effect for avatars added afterwards.
    void set_prefix(const String& p_prefix) { prefix = p_prefix; }

    // Adds the avatar's trackers to the XRServer (no-op when they are there already).
    void add_avatar(uint32_t p_avatar, const String& p_name);
    void remove_avatar(uint32_t p_avatar);
    void remove_all();

    // Once per frame, before the update()s: the skeleton the frames are posed on and its revision
    // (the joint map is rebuilt when it changes). False when there is nothing to update (no
    // avatar, or no map for that skeleton).
    bool set_skeleton(const axis::SourceSkeleton& p_skeleton, uint64_t p_revision);
    // The avatars with trackers, by slot, for the owner to hand each its frame: slot_avatar() is
    // -1 for a removed avatar's slot.
    size_t slot_count() const { return avatars.size(); }
    int64_t slot_avatar(size_t p_slot) const;
    // The newest frame of the slot's avatar (nullptr: none yet). A new frame gives the trackers
    // their joints, root pose and has_tracking_data; none, or one older than `p_stale_seconds`
    // at `p_now_ns`, gives has_tracking_data = false.
    void update(size_t p_slot, const axis::PerformerFrame* p_frame, int64_t p_now_ns, double p_stale_seconds);

    // "" when the avatar has no trackers.
    String tracker_name(uint32_t p_avatar, Tracker p_tracker) const;

  private:
    struct Avatar {
        uint32_t index = 0;
        Ref<XRBodyTracker> body;
        Ref<XRHandTracker> hands[2]; // left, right
        uint64_t sequence = 0;       // of the newest frame published
        bool tracking = false;
    };

    Avatar* find(uint32_t p_avatar);
    const Avatar* find(uint32_t p_avatar) const;
    void publish(Avatar& p_avatar, const axis::SourcePose& p_pose);
    void set_tracking(Avatar& p_avatar, bool p_tracking);

    String prefix = "/axis";
    std::vector<Avatar> avatars; // grows only when an avatar appears

    axis::XrBodyMap map;
    uint64_t map_revision = 0; // skeleton revision the map was built for; 0 = none
    bool map_ok = false;
    axis::XrBodyPose joints;
};

} // namespace godot
