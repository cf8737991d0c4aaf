// AxisMocapXrPublisher: every avatar of one AxisMocapReceiver as an XRBodyTracker and two
// XRHandTrackers on the XRServer, for XRBodyModifier3D, XRHandModifier3D, XRNode3D and the tools
// built on them. Owned by the receiver, main thread only. The joints come from axis::XrBodyMap;
// docs/xr_trackers.md has the conventions and the names.
#pragma once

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

class AxisMocapReceiver;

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

    // Once per frame: each avatar with a new stream frame gets its joints, root pose and
    // has_tracking_data; one without a frame for `p_stale_seconds` gets has_tracking_data = false.
    void update(const AxisMocapReceiver& p_receiver, double p_stale_seconds);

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
    bool ensure_map(const AxisMocapReceiver& p_receiver);
    void publish(Avatar& p_avatar, const axis::SourcePose& p_pose);
    void set_tracking(Avatar& p_avatar, bool p_tracking);

    String prefix = "/axis";
    std::vector<Avatar> avatars; // grows only when an avatar appears

    axis::XrBodyMap map;
    uint64_t map_revision = 0; // receiver source revision the map was built for; 0 = none
    axis::XrBodyPose joints;
};

} // namespace godot
