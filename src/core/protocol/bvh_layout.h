// Where a BVH frame's values sit (docs/protocol.md §2.5): the one description that the stream
// frames (BvhFrame, the encoders, the string decoder), the CSV writer, the simulator and the Axis
// BVH files (bvh_channels.h) share. Optionally 6 reference values (position, then rotation) come
// first; then, per joint in bone-table order, its position (3 values, cm) when it carries one and
// its three Euler angles (degrees) in the configured rotation order. Hips always carries a
// position; the other joints only with displacement.
#pragma once

namespace axis {

struct BvhLayout {
    bool with_disp = false;
    bool with_ref = false;

    // The counts of §2.5 name their layout (180, 186, 354, 360; string frames carry no flags). Any
    // other count reads as no displacement and no reference.
    static constexpr BvhLayout from_value_count(int count) {
        return {count == 354 || count == 360, count == 186 || count == 360};
    }

    constexpr int reference_values() const { return with_ref ? 6 : 0; }
    constexpr bool has_position(int joint) const { return joint == 0 || with_disp; }
    // 6 (position and rotation) or 3 (rotation only).
    constexpr int channel_count(int joint) const { return has_position(joint) ? 6 : 3; }
    // Index of the joint's first value: its position when it carries one, else its rotation.
    constexpr int offset(int joint) const {
        return reference_values() + (with_disp ? 6 * joint : (joint == 0 ? 0 : 3 + 3 * joint));
    }
    // Index of the joint's first rotation value. No branch on the joint: the per-frame fast path.
    constexpr int rotation_offset(int joint) const {
        return reference_values() + (with_disp ? 6 * joint + 3 : 3 + 3 * joint);
    }
    // How many values `joints` joints take, with the reference.
    constexpr int value_count(int joints) const {
        return joints <= 0 ? reference_values() : offset(joints - 1) + channel_count(joints - 1);
    }
    // How many whole joints `count` values hold (0 when not even Hips fits).
    constexpr int joint_count(int count) const {
        const int body = count - reference_values();
        return body < 6 ? 0 : (with_disp ? body / 6 : (body - 3) / 3);
    }
};

} // namespace axis
