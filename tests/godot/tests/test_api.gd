# The bound API matches doc_classes/*.xml: every documented class, property (with its default),
# method, signal and constant exists in ClassDB, and every bound one is documented.
extends "res://test_case.gd"

const CLASSES := [
	"AxisMocapReceiver", "MocapSkeleton", "AxisMocapModifier3D", "AxisMocapRecorder", "AxisMocapProp3D", "AxisMocapCalcCsv"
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
