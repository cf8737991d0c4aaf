#include "axis_mocap_calc_tap.h"

#include "axis_mocap_receiver.h"
#include "bind_macros.h"
#include "calc_dictionary.h"

#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/core/object.hpp>

using namespace godot;

AxisMocapCalcTap::~AxisMocapCalcTap() {
    close();
}

Ref<AxisMocapCalcTap> AxisMocapCalcTap::opened(AxisMocapReceiver& p_receiver, int p_tap, int p_avatar) {
    Ref<AxisMocapCalcTap> handle;
    handle.instantiate();
    handle->receiver_id = ObjectID(p_receiver.get_instance_id());
    handle->tap = p_tap;
    handle->avatar = p_avatar;
    return handle;
}

axis::CalcTaps* AxisMocapCalcTap::taps() const {
    if (tap < 0) {
        return nullptr;
    }
    // A freed receiver took its taps with it; its id then finds nothing (ids are not reused).
    AxisMocapReceiver* receiver = Object::cast_to<AxisMocapReceiver>(ObjectDB::get_instance(receiver_id));
    return receiver ? &receiver->drained_calc_taps() : nullptr;
}

TypedArray<Dictionary> AxisMocapCalcTap::take_frames() {
    TypedArray<Dictionary> result;
    axis::CalcTaps* all = taps();
    if (all == nullptr) {
        return result;
    }
    while (const axis::CalcTapFrame* f = all->next(tap)) {
        Dictionary d =
            f->calc() ? axis_godot::calc_dictionary(*f->calc()) : axis_godot::calc_dictionary(*f->legacy());
        d["avatar"] = int64_t(f->info.avatar_index);
        d["sequence"] = int64_t(f->info.sequence);
        d["time"] = f->info.receive_ns * 1e-9;
        result.push_back(d);
    }
    return result;
}

const axis::CalcTapFrame* AxisMocapCalcTap::next_frame() {
    axis::CalcTaps* all = taps();
    return all ? all->next(tap) : nullptr;
}

int64_t AxisMocapCalcTap::get_pending() const {
    const axis::CalcTaps* all = taps();
    return all ? int64_t(all->pending(tap)) : 0;
}

int64_t AxisMocapCalcTap::get_overflows() const {
    const axis::CalcTaps* all = taps();
    return all ? int64_t(all->overflows(tap)) : 0;
}

bool AxisMocapCalcTap::is_open() const {
    const axis::CalcTaps* all = taps();
    return all && all->is_open(tap);
}

void AxisMocapCalcTap::close() {
    if (axis::CalcTaps* all = taps()) {
        all->close(tap);
    }
    tap = -1; // the id may be reused by the next tap the receiver opens: never touch it again
}

void AxisMocapCalcTap::_bind_methods() {
    AXIS_BIND_METHODS(take_frames, get_pending, get_overflows, get_avatar, is_open, close);
}
