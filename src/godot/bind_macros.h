// Shorthands for _bind_methods, in the style of godot-jolt's misc/bind_macros.hpp. Each name is
// written once: the C++ identifier is the bound name, and a property's accessors are
// set_<name>/get_<name>, so a binding cannot drift from what it binds. They use `self_type` and
// get_class_static(), which GDCLASS defines, so they only work inside a class's _bind_methods.
#pragma once

#include "string_names.h"

#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/core/object.hpp>

// A parenthesised list without its parentheses: AXIS_UNPAREN ("a", "b") is "a", "b". Also forces
// a second expansion where MSVC's traditional preprocessor would pass __VA_ARGS__ as one argument.
#define AXIS_UNPAREN(...) __VA_ARGS__

// A method under its own name; the optional arguments are its parameter names.
#define AXIS_BIND_METHOD(m_name, ...)                                                                        \
    ::godot::ClassDB::bind_method(::godot::D_METHOD(#m_name, ##__VA_ARGS__), &self_type::m_name)

// A method with default values: m_args is the parenthesised list of parameter names, then one
// DEFVAL(...) per trailing parameter that has a default.
#define AXIS_BIND_METHOD_DEFVAL(m_name, m_args, ...)                                                         \
    ::godot::ClassDB::bind_method(::godot::D_METHOD(#m_name, AXIS_UNPAREN m_args), &self_type::m_name,       \
                                  __VA_ARGS__)

// A static method (callable as ClassName.method()).
#define AXIS_BIND_STATIC_METHOD(m_name, ...)                                                                 \
    ::godot::ClassDB::bind_static_method(get_class_static(), ::godot::D_METHOD(#m_name, ##__VA_ARGS__),      \
                                         &self_type::m_name)

#define AXIS_BIND_STATIC_METHOD_DEFVAL(m_name, m_args, ...)                                                  \
    ::godot::ClassDB::bind_static_method(get_class_static(),                                                 \
                                         ::godot::D_METHOD(#m_name, AXIS_UNPAREN m_args),                    \
                                         &self_type::m_name, __VA_ARGS__)

// The property m_name of Variant type m_type (INT, STRING, ...) with its accessors
// set_<m_name>(m_arg) and get_<m_name>(). Anything after m_arg (hint, hint string, usage) goes to
// its PropertyInfo.
#define AXIS_BIND_PROPERTY(m_type, m_name, m_arg, ...)                                                       \
    AXIS_BIND_METHOD(set_##m_name, m_arg);                                                                   \
    AXIS_BIND_METHOD(get_##m_name);                                                                          \
    ::godot::ClassDB::add_property(get_class_static(),                                                       \
                                   ::godot::PropertyInfo(::godot::Variant::m_type, #m_name, ##__VA_ARGS__),  \
                                   "set_" #m_name, "get_" #m_name)

namespace axis_godot {
// The hint string of a range property, "min,max[,rest]" (rest: step, or_greater, suffix:...),
// built from the core's constants for the bounds, so the inspector offers what the setter keeps.
inline godot::String range_hint(double p_min, double p_max, const char* p_rest = "") {
    const godot::String hint = godot::String::num(p_min) + godot::String(",") + godot::String::num(p_max);
    return *p_rest ? hint + godot::String(",") + godot::String(p_rest) : hint;
}
} // namespace axis_godot

// A property with a range hint ("min,max[,step][,or_greater][,suffix:...]", see range_hint).
#define AXIS_BIND_PROPERTY_RANGE(m_type, m_name, m_arg, m_range)                                             \
    AXIS_BIND_PROPERTY(m_type, m_name, m_arg, ::godot::PROPERTY_HINT_RANGE, m_range)

// An enum property (an INT); m_labels are the inspector's names of the values, comma-separated.
#define AXIS_BIND_PROPERTY_ENUM(m_name, m_arg, m_labels, ...)                                                \
    AXIS_BIND_PROPERTY(INT, m_name, m_arg, ::godot::PROPERTY_HINT_ENUM, m_labels, ##__VA_ARGS__)

// A node path property restricted to nodes of class m_class (a string).
#define AXIS_BIND_PROPERTY_NODE_PATH(m_name, m_arg, m_class)                                                 \
    AXIS_BIND_PROPERTY(NODE_PATH, m_name, m_arg, ::godot::PROPERTY_HINT_NODE_PATH_VALID_TYPES, m_class)

// A property saved with the resource or scene but not shown in the inspector.
#define AXIS_BIND_STORED_PROPERTY(m_type, m_name, m_arg)                                                     \
    AXIS_BIND_PROPERTY(m_type, m_name, m_arg, ::godot::PROPERTY_HINT_NONE, "",                               \
                       ::godot::PROPERTY_USAGE_STORAGE)

// A signal named AXIS_NAME(m_name) (string_names.h holds every signal name, so that emitting one
// builds no StringName). The optional arguments are AXIS_ARG(...)s.
#define AXIS_ADD_SIGNAL(m_name, ...) ADD_SIGNAL(::godot::MethodInfo(AXIS_NAME(m_name), ##__VA_ARGS__))

// One argument of a signal: its Variant type (INT, STRING, ...) and its name.
#define AXIS_ARG(m_type, m_name) ::godot::PropertyInfo(::godot::Variant::m_type, m_name)

// Several methods without parameters, each under its own name: AXIS_BIND_METHODS(start, stop).
#define AXIS_BIND_METHODS(...) AXIS_FOR_EACH(AXIS_BIND_METHOD, __VA_ARGS__)

// Every constant of an enum, in order: AXIS_BIND_ENUM_CONSTANTS(HIPS_OFF, HIPS_ON, HIPS_SCALED).
#define AXIS_BIND_ENUM_CONSTANTS(...) AXIS_FOR_EACH(BIND_ENUM_CONSTANT, __VA_ARGS__)

// m_macro(x); for each x of up to ten arguments (add a case below for more). The AXIS_UNPAREN
// around each step makes MSVC's traditional preprocessor split __VA_ARGS__ as the others do.
#define AXIS_FOR_EACH(m_macro, ...)                                                                          \
    AXIS_UNPAREN(AXIS_PICK_11TH(__VA_ARGS__, AXIS_EACH_10, AXIS_EACH_9, AXIS_EACH_8, AXIS_EACH_7,            \
                                AXIS_EACH_6, AXIS_EACH_5, AXIS_EACH_4, AXIS_EACH_3, AXIS_EACH_2,             \
                                AXIS_EACH_1, )(m_macro, __VA_ARGS__))
#define AXIS_PICK_11TH(m_1, m_2, m_3, m_4, m_5, m_6, m_7, m_8, m_9, m_10, m_pick, ...) m_pick
// One line per step, read as the table it is (clang-format would break each in three).
// clang-format off
#define AXIS_EACH_1(m, m_x) m(m_x);
#define AXIS_EACH_2(m, m_x, ...) m(m_x); AXIS_UNPAREN(AXIS_EACH_1(m, __VA_ARGS__))
#define AXIS_EACH_3(m, m_x, ...) m(m_x); AXIS_UNPAREN(AXIS_EACH_2(m, __VA_ARGS__))
#define AXIS_EACH_4(m, m_x, ...) m(m_x); AXIS_UNPAREN(AXIS_EACH_3(m, __VA_ARGS__))
#define AXIS_EACH_5(m, m_x, ...) m(m_x); AXIS_UNPAREN(AXIS_EACH_4(m, __VA_ARGS__))
#define AXIS_EACH_6(m, m_x, ...) m(m_x); AXIS_UNPAREN(AXIS_EACH_5(m, __VA_ARGS__))
#define AXIS_EACH_7(m, m_x, ...) m(m_x); AXIS_UNPAREN(AXIS_EACH_6(m, __VA_ARGS__))
#define AXIS_EACH_8(m, m_x, ...) m(m_x); AXIS_UNPAREN(AXIS_EACH_7(m, __VA_ARGS__))
#define AXIS_EACH_9(m, m_x, ...) m(m_x); AXIS_UNPAREN(AXIS_EACH_8(m, __VA_ARGS__))
#define AXIS_EACH_10(m, m_x, ...) m(m_x); AXIS_UNPAREN(AXIS_EACH_9(m, __VA_ARGS__))
// clang-format on
