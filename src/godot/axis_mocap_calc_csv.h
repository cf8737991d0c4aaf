// AxisMocapCalcCsv: keeps the recent Calc frames of one avatar, every frame of a lossless Calc tap
// (capture_calc_tap, an AxisMocapCalcTap) or the frames a script hands it (capture, e.g.
// AxisMocapReceiver.get_calc_frame()),
// and writes them with the core's CsvWriter, the writer of `axis-mocap csv`, so the editor's export
// and the CLI's have one column layout and one number format.
#pragma once

#include "axis_mocap_calc_tap.h"
#include "core/protocol/calc_frame.h"
#include "mocap_enums.h"

#include <godot_cpp/classes/ref_counted.hpp>
#include <godot_cpp/variant/dictionary.hpp>
#include <godot_cpp/variant/string.hpp>

#include <deque>
#include <vector>

namespace godot {

class AxisMocapCalcCsv : public RefCounted {
    GDCLASS(AxisMocapCalcCsv, RefCounted)

  public:
    void set_max_frames(int p_max_frames);
    int get_max_frames() const { return max_frames; }

    bool capture(const Dictionary& p_frame, double p_time);
    // Every frame of the tap not yet taken (AxisMocapReceiver::open_calc_tap), stamped with its
    // receive time. Returns how many were kept.
    int capture_calc_tap(const Ref<AxisMocapCalcTap>& p_tap);
    int get_frame_count() const { return int(frames.size()); }
    void clear();
    Error write(const String& p_path, mocap_enums::AxisMocapReceiver::SkeletonKind p_skeleton,
                int p_avatar_index, const String& p_avatar_name) const;

  protected:
    static void _bind_methods();

  private:
    // One kept frame: only what get_calc_frame() carries (no avatar, no category).
    struct Kept {
        double time = 0;
        uint32_t frame_index = 0;
        uint32_t mask = 0;
        std::vector<axis::CalcBodyPart> parts;
    };

    void keep(Kept&& p_kept);

    std::deque<Kept> frames;
    int max_frames = 60 * 120; // two minutes at 60 Hz
    Variant last_key;
};

} // namespace godot
