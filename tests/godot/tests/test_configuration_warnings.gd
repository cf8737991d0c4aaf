# Every node says what is wrong with its setup (the Scene dock's warning sign), and says it again
# when the cause changes; MocapSkeleton keeps bone_map and calibration stored but out of the
# inspector, whose mapping table edits them.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")

var _changed: Array[Node] = []


## Under the tree's edited scene root, Node.update_configuration_warnings() emits
## SceneTree.node_configuration_warning_changed: count those per node.
func _watch_updates(root: Node) -> void:
	get_tree().edited_scene_root = root
	get_tree().node_configuration_warning_changed.connect(func(node: Node) -> void: _changed.append(node))


func _updates_of(node: Node) -> int:
	return _changed.count(node)


## The engine reports re-checks (update_configuration_warnings) only in editor builds; an export
## template (e.g. a Windows template under Wine) has the warnings but no re-check signal.
func _check_rechecked(condition: bool, message: String) -> void:
	if OS.has_feature("editor"):
		check(condition, message)
	else:
		print("    (not checked on an export template: %s)" % message)


func _has(warnings: PackedStringArray, text: String) -> bool:
	for w in warnings:
		if w.contains(text):
			return true
	return false


func _exit_tree() -> void:
	if get_tree().edited_scene_root == self:
		get_tree().edited_scene_root = null


func test_modifier_warns_about_receiver_and_mapping() -> void:
	_watch_updates(self)
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	receiver.autostart = false
	receiver.name = "Receiver"
	add_child(receiver)
	var skeleton := Rigs.rotated_humanoid_rig()
	add_child(skeleton)
	var modifier := AxisMocapModifier3D.new()
	skeleton.add_child(modifier)

	var w: PackedStringArray = modifier.get_configuration_warnings()
	check(_has(w, "No receiver"), "no receiver is reported: %s" % str(w))
	check(_has(w, "No mocap_skeleton"), "no mapping resource is reported: %s" % str(w))

	var before := _updates_of(modifier)
	modifier.receiver = modifier.get_path_to(skeleton)
	_check_rechecked(_updates_of(modifier) > before, "setting receiver re-checks the warnings")
	w = modifier.get_configuration_warnings()
	check(_has(w, "is not an AxisMocapReceiver"), "a path to another node is reported: %s" % str(w))
	modifier.receiver = modifier.get_path_to(receiver)
	w = modifier.get_configuration_warnings()
	check(not _has(w, "receiver"), "a valid receiver clears its warning: %s" % str(w))

	var mapping := MocapSkeleton.new()
	before = _updates_of(modifier)
	modifier.mocap_skeleton = mapping
	_check_rechecked(_updates_of(modifier) > before, "setting mocap_skeleton re-checks the warnings")
	w = modifier.get_configuration_warnings()
	check(_has(w, "The bone mapping is invalid") and _has(w, "Hips"), "an empty mapping is invalid: %s" % str(w))

	before = _updates_of(modifier)
	mapping.auto_map(skeleton)
	_check_rechecked(_updates_of(modifier) > before, "editing the mapping re-checks the modifier's warnings")
	w = modifier.get_configuration_warnings()
	check_eq(w.size(), 0, "auto-mapped onto a humanoid with a receiver: no warnings (%s)" % str(w))

	mapping.set_target_bone("Hips", "NoSuchBone")
	w = modifier.get_configuration_warnings()
	check(_has(w, "NoSuchBone"), "a mapping to a missing bone is reported: %s" % str(w))

	# A replaced resource no longer drives this modifier's warnings.
	modifier.mocap_skeleton = MocapSkeleton.new()
	before = _updates_of(modifier)
	mapping.auto_map(skeleton)
	check_eq(_updates_of(modifier), before, "the old resource is disconnected")


func test_modifier_without_a_skeleton_parent() -> void:
	var modifier := AxisMocapModifier3D.new()
	add_child(modifier)
	# SkeletonModifier3D's own warning covers the parent; ours do not repeat it.
	var w: PackedStringArray = modifier.get_configuration_warnings()
	check(_has(w, "No receiver") and _has(w, "No mocap_skeleton"), "still names what else is missing: %s" % str(w))


func test_recorder_warns_without_modifier_or_player() -> void:
	_watch_updates(self)
	var recorder := AxisMocapRecorder.new()
	add_child(recorder)
	var w: PackedStringArray = recorder.get_configuration_warnings()
	check(_has(w, "No modifier"), "no modifier: %s" % str(w))
	check(_has(w, "No animation_player"), "no player: %s" % str(w))

	var skeleton := Rigs.rotated_humanoid_rig()
	add_child(skeleton)
	var modifier := AxisMocapModifier3D.new()
	skeleton.add_child(modifier)
	var player := AnimationPlayer.new()
	add_child(player)
	var before := _updates_of(recorder)
	recorder.modifier = recorder.get_path_to(player)
	recorder.animation_player = recorder.get_path_to(modifier)
	_check_rechecked(_updates_of(recorder) >= before + 2, "each path change re-checks the warnings")
	w = recorder.get_configuration_warnings()
	check(_has(w, "is not an AxisMocapModifier3D") and _has(w, "is not an AnimationPlayer"), "swapped paths: %s" % str(w))
	recorder.modifier = recorder.get_path_to(modifier)
	recorder.animation_player = recorder.get_path_to(player)
	check_eq(recorder.get_configuration_warnings().size(), 0, "a modifier and a player: no warnings")


func test_receiver_warns_about_port_and_host() -> void:
	_watch_updates(self)
	var receiver := AxisMocapReceiver.new()
	receiver.autostart = false
	receiver.simulate = false
	add_child(receiver)
	check_eq(receiver.get_configuration_warnings().size(), 0, "the defaults (TCP 127.0.0.1:7001) are fine")
	var before := _updates_of(receiver)
	receiver.port = 0
	_check_rechecked(_updates_of(receiver) > before, "a port change re-checks the warnings")
	var w: PackedStringArray = receiver.get_configuration_warnings()
	check(_has(w, "Port 0") and _has(w, "7001"), "TCP port 0: %s" % str(w))
	receiver.transport = AxisMocapReceiver.TRANSPORT_UDP
	w = receiver.get_configuration_warnings()
	check(_has(w, "Port 0") and _has(w, "7004"), "UDP port 0: %s" % str(w))
	receiver.host = ""
	w = receiver.get_configuration_warnings()
	check(_has(w, "No host"), "an empty host: %s" % str(w))
	receiver.simulate = true
	check_eq(receiver.get_configuration_warnings().size(), 0, "the simulator needs no host or port")
	before = _updates_of(receiver)
	receiver.simulator_file = "res://no_such_take.axcap"
	_check_rechecked(_updates_of(receiver) > before, "a simulator_file change re-checks the warnings")
	w = receiver.get_configuration_warnings()
	check(_has(w, "no_such_take.axcap") and _has(w, "does not exist"), "a missing simulator file: %s" % str(w))
	receiver.simulator_file = ""
	check_eq(receiver.get_configuration_warnings().size(), 0, "no file: the built-in walk")


func test_bone_map_and_calibration_are_stored_but_not_in_the_inspector() -> void:
	var usage := {}
	for p in ClassDB.class_get_property_list("MocapSkeleton", true):
		usage[p["name"]] = int(p["usage"])
	for name in ["bone_map", "calibration"]:
		check(usage.has(name), "%s is a property" % name)
		check(usage.get(name, 0) & PROPERTY_USAGE_STORAGE, "%s is saved" % name)
		check(not (usage.get(name, 0) & PROPERTY_USAGE_EDITOR), "%s is not shown in the inspector" % name)
	check(usage.get("lock_horizontal", 0) & PROPERTY_USAGE_EDITOR, "ordinary settings stay visible")
	# Saved and loaded back, the hidden properties keep their values.
	var mapping := MocapSkeleton.new()
	mapping.set_target_bone("Hips", "Pelvis")
	mapping.calibration = PackedFloat32Array([1.0, 2.0, 3.0])
	var path := "user://test_hidden_properties.tres"
	check_eq(ResourceSaver.save(mapping, path), OK, "saved")
	var loaded := ResourceLoader.load(path, "", ResourceLoader.CACHE_MODE_IGNORE) as MocapSkeleton
	if check(loaded != null, "loaded back"):
		check_eq(loaded.get_target_bone("Hips"), "Pelvis", "bone_map survives the round trip")
		check_eq(loaded.calibration, PackedFloat32Array([1.0, 2.0, 3.0]), "calibration survives the round trip")
	DirAccess.remove_absolute(ProjectSettings.globalize_path(path))
