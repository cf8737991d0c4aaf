// AxisMocapReceiver's Calc (raw sensor) data: the newest frame of an avatar (get_calc_frame, the
// calc_frame_received signal) and the lossless Calc taps (core/live/calc_taps.h), which keep every
// frame of an avatar for a logger or a CSV export that reads slower than the stream. Scripts hold
// a tap through its handle (axis_mocap_calc_tap.h), which closes it when freed.
#include "axis_mocap_receiver.h"

#include "bind_macros.h"
#include "calc_dictionary.h"
#include "godot_conversions.h"

#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/variant/utility_functions.hpp>

using namespace godot;

Dictionary AxisMocapReceiver::get_calc_frame(int p_avatar) const {
    if (p_avatar < 0) {
        return Dictionary();
    }
    if (receiver->latest_calc(uint32_t(p_avatar), scratch_calc)) {
        return axis_godot::calc_dictionary(scratch_calc);
    }
    axis::LegacyCalcFrame legacy;
    if (receiver->latest_calc_legacy(uint32_t(p_avatar), legacy)) {
        return axis_godot::calc_dictionary(legacy);
    }
    return Dictionary();
}

void AxisMocapReceiver::poll_calc_frames() {
    receiver->avatars(scratch_avatars);
    for (const axis::AvatarInfo& avatar : scratch_avatars) {
        axis::FrameInfo info;
        if (!receiver->latest_calc(avatar.avatar_index, scratch_calc, &info)) {
            continue;
        }
        if (calc_sequence.size() <= avatar.avatar_index) {
            calc_sequence.resize(avatar.avatar_index + 1, 0);
        }
        if (calc_sequence[avatar.avatar_index] != info.sequence) {
            calc_sequence[avatar.avatar_index] = info.sequence;
            emit_signal(AXIS_NAME(calc_frame_received), int64_t(avatar.avatar_index));
        }
    }
}

void AxisMocapReceiver::drain_record_queue() {
    feed.drain(*receiver, &calc_taps);
}

Ref<AxisMocapCalcTap> AxisMocapReceiver::open_calc_tap(int p_avatar, int p_capacity) {
    ERR_FAIL_COND_V_MSG(p_avatar < 0, Ref<AxisMocapCalcTap>(), "AxisMocapReceiver: no such avatar.");
    ERR_FAIL_COND_V_MSG(p_capacity < 1, Ref<AxisMocapCalcTap>(),
                        "AxisMocapReceiver: a Calc tap holds at least one frame.");
    drain_record_queue(); // frames queued before the tap opened belong to nobody
    const int tap = calc_taps.open(uint32_t(p_avatar), size_t(p_capacity));
    if (calc_tap_reported.size() <= size_t(tap)) {
        calc_tap_reported.resize(size_t(tap) + 1, 0);
    }
    calc_tap_reported[size_t(tap)] = 0;
    return AxisMocapCalcTap::opened(*this, tap, p_avatar);
}

axis::CalcTaps& AxisMocapReceiver::drained_calc_taps() {
    drain_record_queue();
    return calc_taps;
}

void AxisMocapReceiver::report_calc_tap_overflows() {
    for (size_t tap = 0; tap < calc_tap_reported.size(); ++tap) {
        const uint64_t lost = calc_taps.overflows(int(tap));
        if (!calc_taps.is_open(int(tap)) || lost == calc_tap_reported[tap]) {
            continue;
        }
        const String message =
            vformat("AxisMocapReceiver: a Calc tap of avatar %d lost %d frames (%d in all): "
                    "AxisMocapCalcTap.take_frames() was not called often enough.",
                    calc_taps.avatar(int(tap)), int64_t(lost - calc_tap_reported[tap]), int64_t(lost));
        calc_tap_reported[tap] = lost;
        UtilityFunctions::push_warning(message);
        emit_signal(AXIS_NAME(error_occurred), message);
    }
}

void AxisMocapReceiver::bind_calc_methods() {
    AXIS_BIND_METHOD(get_calc_frame, "avatar");
    AXIS_BIND_METHOD_DEFVAL(open_calc_tap, ("avatar", "capacity"),
                            DEFVAL(int(axis::CalcTaps::kDefaultFrames)));
}
