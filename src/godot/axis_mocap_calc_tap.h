// AxisMocapCalcTap: a script's handle on one lossless Calc tap of an AxisMocapReceiver
// (core/live/calc_taps.h), made by AxisMocapReceiver.open_calc_tap(). The tap closes when the
// handle is freed (its last reference dropped) or close() is called, so a script that forgets a
// tap leaves no ring filling behind it. The handle holds the receiver's ObjectID, not a pointer:
// one that outlives its receiver reads nothing and is not open.
//
// Main thread only, as the receiver's taps.
#pragma once

#include <godot_cpp/classes/ref_counted.hpp>
#include <godot_cpp/core/object_id.hpp>
#include <godot_cpp/variant/dictionary.hpp>
#include <godot_cpp/variant/typed_array.hpp>

namespace axis {
struct CalcTapFrame;
class CalcTaps;
} // namespace axis

namespace godot {

class AxisMocapReceiver;

class AxisMocapCalcTap : public RefCounted {
    GDCLASS(AxisMocapCalcTap, RefCounted)

  public:
    ~AxisMocapCalcTap() override;

    // The handle of tap `p_tap` (on `p_avatar`) that `p_receiver` just opened.
    static Ref<AxisMocapCalcTap> opened(AxisMocapReceiver& p_receiver, int p_tap, int p_avatar);

    // Every frame not taken before, oldest first, as Dictionaries; empties the tap.
    TypedArray<Dictionary> take_frames();
    int64_t get_pending() const;
    int64_t get_overflows() const;
    int get_avatar() const { return avatar; }
    bool is_open() const;
    void close();
    // The oldest frame not taken before, or nullptr: for AxisMocapCalcCsv, no Dictionary on the way.
    // Valid until the receiver takes in more frames.
    const axis::CalcTapFrame* next_frame();

  protected:
    static void _bind_methods();

  private:
    // The receiver's taps (the record queue drained), or nullptr when the tap is closed or the
    // receiver is gone.
    axis::CalcTaps* taps() const;

    ObjectID receiver_id;
    int tap = -1; // the core tap's id in the receiver's CalcTaps; -1 once closed
    int avatar = -1;
};

} // namespace godot
