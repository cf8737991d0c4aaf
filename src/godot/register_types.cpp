#include "register_types.h"

#include "axis_mocap_calc_csv.h"
#include "axis_mocap_calc_tap.h"
#include "axis_mocap_modifier_3d.h"
#include "axis_mocap_prop_3d.h"
#include "axis_mocap_receiver.h"
#include "axis_mocap_recorder.h"
#include "mocap_skeleton.h"
#include "string_names.h"

#include <gdextension_interface.h>
#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/core/defs.hpp>
#include <godot_cpp/godot.hpp>

using namespace godot;

void initialize_axis_mocap(ModuleInitializationLevel p_level) {
    if (p_level != MODULE_INITIALIZATION_LEVEL_SCENE) {
        return;
    }
    AxisStringNames::create(); // _bind_methods names the signals with them
    // Registered as normal (not runtime) classes: they run in the editor too, for live preview and
    // recording without playing the scene.
    GDREGISTER_CLASS(AxisMocapReceiver);
    GDREGISTER_CLASS(MocapSkeleton);
    GDREGISTER_CLASS(AxisMocapModifier3D);
    GDREGISTER_CLASS(AxisMocapRecorder);
    GDREGISTER_CLASS(AxisMocapProp3D);
    GDREGISTER_CLASS(AxisMocapCalcCsv);
    GDREGISTER_CLASS(AxisMocapCalcTap);
}

void uninitialize_axis_mocap(ModuleInitializationLevel p_level) {
    if (p_level == MODULE_INITIALIZATION_LEVEL_SCENE) {
        AxisStringNames::destroy();
    }
}

extern "C" {
GDExtensionBool GDE_EXPORT axis_mocap_library_init(GDExtensionInterfaceGetProcAddress p_get_proc_address,
                                                   GDExtensionClassLibraryPtr p_library,
                                                   GDExtensionInitialization* r_initialization) {
    GDExtensionBinding::InitObject init_obj(p_get_proc_address, p_library, r_initialization);
    init_obj.register_initializer(initialize_axis_mocap);
    init_obj.register_terminator(uninitialize_axis_mocap);
    init_obj.set_minimum_library_initialization_level(MODULE_INITIALIZATION_LEVEL_SCENE);
    return init_obj.init();
}
}
