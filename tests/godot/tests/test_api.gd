# The bound API matches doc_classes/*.xml: every documented class, property (with its default),
# method, signal and constant exists in ClassDB, and every bound one is documented.
extends "res://test_case.gd"

const CLASSES := [
	"AxisMocapReceiver",
	"MocapSkeleton",
	"AxisMocapModifier3D",
	"AxisMocapRecorder",
	"AxisMocapProp3D",
	"AxisMocapCalcCsv",
	"AxisMocapCalcTap",
]


func doc_dir() -> String:
	return ProjectSettings.globalize_path("res://").path_join("../../../doc_classes").simplify_path()


## {members: {name: default}, methods: [...], signals: [...], constants: [...]} from one XML file.
func read_doc(path: String) -> Dictionary:
	var doc := {"members": {}, "methods": [], "signals": [], "constants": [], "class": ""}
	var parser := XMLParser.new()
	if parser.open(path) != OK:
		return doc
	while parser.read() == OK:
		if parser.get_node_type() != XMLParser.NODE_ELEMENT:
			continue
		match parser.get_node_name():
			"class":
				doc["class"] = parser.get_named_attribute_value_safe("name")
			"member":
				doc["members"][parser.get_named_attribute_value_safe("name")] = parser.get_named_attribute_value_safe("default")
			"method":
				doc["methods"].append(parser.get_named_attribute_value_safe("name"))
			"signal":
				doc["signals"].append(parser.get_named_attribute_value_safe("name"))
			"constant":
				doc["constants"].append(parser.get_named_attribute_value_safe("name"))
	return doc


func own_methods(cls: String) -> Array:
	var names := []
	for m in ClassDB.class_get_method_list(cls, true):
		var n: String = m["name"]
		if not n.begins_with("_"):
			names.append(n)
	return names


func test_every_class_is_registered_and_documented() -> void:
	for cls in CLASSES:
		check(ClassDB.class_exists(cls), cls + " is registered")
		check(FileAccess.file_exists(doc_dir().path_join(cls + ".xml")), cls + " has doc_classes/" + cls + ".xml")
	check(ClassDB.is_parent_class("AxisMocapModifier3D", "SkeletonModifier3D"), "the modifier is a SkeletonModifier3D")
	check(ClassDB.is_parent_class("MocapSkeleton", "Resource"), "MocapSkeleton is a Resource")
	check(ClassDB.is_parent_class("AxisMocapReceiver", "Node"), "the receiver is a Node")
	check(ClassDB.is_parent_class("AxisMocapRecorder", "Node"), "the recorder is a Node")
	check(ClassDB.is_parent_class("AxisMocapCalcCsv", "RefCounted"), "the CSV writer is a RefCounted")
	check(ClassDB.is_parent_class("AxisMocapCalcTap", "RefCounted"), "a Calc tap is a RefCounted handle")
	for m in ClassDB.class_get_method_list("AxisMocapReceiver", true):
		if m["name"] == "open_calc_tap":
			check_eq(String(m["return"]["class_name"]), "AxisMocapCalcTap", "open_calc_tap returns the handle")
	for m in ClassDB.class_get_method_list("AxisMocapCalcCsv", true):
		if m["name"] == "capture_calc_tap":
			check_eq(m["args"].size(), 1, "capture_calc_tap takes the handle only")
			check_eq(String(m["args"][0]["class_name"]), "AxisMocapCalcTap", "typed as the handle")
	for gone in ["close_calc_tap", "take_calc_frames", "get_calc_tap_overflows", "get_calc_tap_pending"]:
		check(not ClassDB.class_has_method("AxisMocapReceiver", gone, true), "the integer tap API is gone: %s" % gone)


## The skeleton kind and rotation order enums live in src/godot/mocap_enums.h but are bound, named
## and typed as AxisMocapReceiver's, as before: the constants, their values, the enum names of the
## properties and arguments that take them (also MocapSkeleton's and AxisMocapCalcCsv's).
func test_skeleton_enums_are_the_receivers() -> void:
	var kind: AxisMocapReceiver.SkeletonKind = AxisMocapReceiver.SKELETON_AXIS_NEURON
	check_eq(AxisMocapReceiver.SKELETON_AXIS_STUDIO, 0, "SKELETON_AXIS_STUDIO")
	check_eq(kind, 1, "SKELETON_AXIS_NEURON")
	var order: AxisMocapReceiver.RotationOrder = AxisMocapReceiver.ROTATION_ORDER_ZYX
	check_eq(order, 5, "ROTATION_ORDER_ZYX")
	check_eq(AxisMocapReceiver.ROTATION_ORDER_YXZ, 2, "ROTATION_ORDER_YXZ")
	check_eq(
		ClassDB.class_get_enum_constants("AxisMocapReceiver", "SkeletonKind", true),
		PackedStringArray(["SKELETON_AXIS_STUDIO", "SKELETON_AXIS_NEURON"]),
		"AxisMocapReceiver.SkeletonKind"
	)
	check_eq(
		ClassDB.class_get_enum_constants("AxisMocapReceiver", "RotationOrder", true),
		PackedStringArray(
			[
				"ROTATION_ORDER_XYZ",
				"ROTATION_ORDER_XZY",
				"ROTATION_ORDER_YXZ",
				"ROTATION_ORDER_YZX",
				"ROTATION_ORDER_ZXY",
				"ROTATION_ORDER_ZYX",
			]
		),
		"AxisMocapReceiver.RotationOrder"
	)
	var enum_name := String(ClassDB.class_get_integer_constant_enum("AxisMocapReceiver", "SKELETON_AXIS_NEURON", true))
	check_eq(enum_name, "SkeletonKind", "its enum")
	var typed := {}  # "Class.method(arg)": the enum its argument is typed with
	for cls in ["AxisMocapReceiver", "MocapSkeleton", "AxisMocapCalcCsv"]:
		for m in ClassDB.class_get_method_list(cls, true):
			for a in m["args"]:
				if a["name"] in ["skeleton_kind", "skeleton"]:
					typed["%s.%s(%s)" % [cls, m["name"], a["name"]]] = String(a["class_name"])
	for key in [
		"AxisMocapReceiver.get_bone_names(skeleton_kind)",
		"MocapSkeleton.get_axis_bone_names(skeleton_kind)",
		"MocapSkeleton.get_hand_bone_names(skeleton_kind)",
		"AxisMocapCalcCsv.write(skeleton)",
	]:
		check_eq(typed.get(key, "missing"), "AxisMocapReceiver.SkeletonKind", key)
	for m in ClassDB.class_get_method_list("MocapSkeleton", true):
		if m["name"] == "get_source_skeleton":
			check_eq(String(m["return"]["class_name"]), "AxisMocapReceiver.SkeletonKind", "MocapSkeleton.get_source_skeleton()")
	# Typed GDScript passes the receiver's constant to MocapSkeleton's static method, and the
	# property of a resource takes it.
	check_eq(MocapSkeleton.get_axis_bone_names(kind), AxisMocapReceiver.get_bone_names(kind), "the same bones")
	var skeleton := MocapSkeleton.new()
	skeleton.source_skeleton = kind
	check_eq(skeleton.source_skeleton, AxisMocapReceiver.SKELETON_AXIS_NEURON, "MocapSkeleton.source_skeleton")


func test_docs_and_bindings_agree() -> void:
	for cls in CLASSES:
		var doc := read_doc(doc_dir().path_join(cls + ".xml"))
		check_eq(doc["class"], cls, "class name in the XML")
		var bound_methods := own_methods(cls)
		var instance = ClassDB.instantiate(cls)
		for member in doc["members"]:
			var found := false
			for p in ClassDB.class_get_property_list(cls, true):
				if p["name"] == member:
					found = true
			check(found, "%s.%s is a bound property" % [cls, member])
			var documented: String = doc["members"][member]
			if found and documented != "" and instance != null:
				check_eq(var_to_str(instance.get(member)), documented.replace("&quot;", "\""), "%s.%s default" % [cls, member])
		for method in doc["methods"]:
			check(ClassDB.class_has_method(cls, method, true), "%s.%s() is bound" % [cls, method])
		for method in bound_methods:
			var is_accessor := false
			for p in ClassDB.class_get_property_list(cls, true):
				if ClassDB.class_get_property_setter(cls, p["name"]) == method or ClassDB.class_get_property_getter(cls, p["name"]) == method:
					is_accessor = true
			check(is_accessor or doc["methods"].has(method), "%s.%s() is documented" % [cls, method])
		for sig in doc["signals"]:
			check(ClassDB.class_has_signal(cls, sig), "%s signal %s exists" % [cls, sig])
		for s in ClassDB.class_get_signal_list(cls, true):
			check(doc["signals"].has(s["name"]), "%s signal %s is documented" % [cls, s["name"]])
		for c in doc["constants"]:
			check(ClassDB.class_has_integer_constant(cls, c), "%s.%s exists" % [cls, c])
		for c in ClassDB.class_get_integer_constant_list(cls, true):
			check(doc["constants"].has(c), "%s.%s is documented" % [cls, c])
		if instance is Node:
			instance.free()
