#pragma once

#include <godot_cpp/core/class_db.hpp>

void initialize_axis_mocap(godot::ModuleInitializationLevel p_level);
void uninitialize_axis_mocap(godot::ModuleInitializationLevel p_level);
