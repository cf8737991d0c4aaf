extends SceneTree
## Writes every class the axis_mocap GDExtension registers as it is bound, one line per property
## (with its hint, usage, accessors and default), method (arguments, defaults, flags), signal and
## constant, so that a change of the bindings can be diffed against the build before it:
##   godot --headless --path tests/godot/project -s "$PWD/tools/dump_bound_api.gd" -- api.txt
## (run tests/godot/run.sh or tools/install_addon.py first, so the project has the library).
## Methods are sorted by name and their registration ids left out: neither is part of the API.


func _init() -> void:
	var args := OS.get_cmdline_user_args()
	if args.size() != 1:
		push_error("usage: ... -s tools/dump_bound_api.gd -- OUTPUT_FILE")
		quit(2)
		return
	var out := PackedStringArray()
	var classes := Array(ClassDB.get_class_list()).filter(
		func(c: String) -> bool: return ClassDB.class_get_api_type(c) == ClassDB.API_EXTENSION
	)
	classes.sort()
	for cls: String in classes:
		out.append("class %s : %s" % [cls, ClassDB.get_parent_class(cls)])
		for p in ClassDB.class_get_property_list(cls, true):
			var default = ClassDB.class_get_property_default_value(cls, p["name"])
			out.append(
				(
					"  property %s setter=%s getter=%s default=%s"
					% [
						str(p),
						ClassDB.class_get_property_setter(cls, p["name"]),
						ClassDB.class_get_property_getter(cls, p["name"]),
						var_to_str(default)
					]
				)
			)
		var methods := []
		for m in ClassDB.class_get_method_list(cls, true):
			m.erase("id")
			methods.append("  method " + str(m))
		methods.sort()
		out.append_array(PackedStringArray(methods))
		for s in ClassDB.class_get_signal_list(cls, true):
			out.append("  signal " + str(s))
		for c in ClassDB.class_get_integer_constant_list(cls, true):
			var enum_name := ClassDB.class_get_integer_constant_enum(cls, c, true)
			out.append("  constant %s = %d enum=%s" % [c, ClassDB.class_get_integer_constant(cls, c), enum_name])
	var file := FileAccess.open(args[0], FileAccess.WRITE)
	if file == null:
		push_error("cannot write %s" % args[0])
		quit(1)
		return
	file.store_string("\n".join(out) + "\n")
	file.close()
	quit(0)
