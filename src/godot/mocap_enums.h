// The two enums of the performer skeleton (its kind and its Euler rotation order), in one small
// header for every class that takes them: AxisMocapReceiver binds them, MocapSkeleton and
// AxisMocapCalcCsv take them, neither needs the receiver's header for that.
//
// Godot names a bound enum after the last two scopes of the C++ name given to VARIANT_ENUM_CAST
// ("mocap_enums::AxisMocapReceiver::SkeletonKind" is "AxisMocapReceiver.SkeletonKind"), and scripts
// and the docs know these as AxisMocapReceiver's. So they are declared in a struct of that name,
// which the class AxisMocapReceiver derives from (its _bind_methods binds the constants): one C++
// type, seen from GDScript exactly as before (AxisMocapReceiver.SKELETON_AXIS_NEURON).
#pragma once

#include "core/protocol/bone_table.h"
#include "core/protocol/rotation_order.h"

#include <godot_cpp/core/binder_common.hpp>

namespace godot::mocap_enums {

struct AxisMocapReceiver {
    // Order as axis::RotationOrder.
    enum RotationOrder {
        ROTATION_ORDER_XYZ,
        ROTATION_ORDER_XZY,
        ROTATION_ORDER_YXZ,
        ROTATION_ORDER_YZX,
        ROTATION_ORDER_ZXY,
        ROTATION_ORDER_ZYX,
    };
    enum SkeletonKind { SKELETON_AXIS_STUDIO, SKELETON_AXIS_NEURON };
};

} // namespace godot::mocap_enums

VARIANT_ENUM_CAST(mocap_enums::AxisMocapReceiver::RotationOrder);
VARIANT_ENUM_CAST(mocap_enums::AxisMocapReceiver::SkeletonKind);

namespace axis_godot {

// The core's values of the bound enums.
inline axis::SkeletonKind to_core(godot::mocap_enums::AxisMocapReceiver::SkeletonKind p_kind) {
    return p_kind == godot::mocap_enums::AxisMocapReceiver::SKELETON_AXIS_NEURON
               ? axis::SkeletonKind::AxisNeuron
               : axis::SkeletonKind::AxisStudio;
}
inline axis::RotationOrder to_core(godot::mocap_enums::AxisMocapReceiver::RotationOrder p_order) {
    return axis::RotationOrder(int(p_order));
}

} // namespace axis_godot
