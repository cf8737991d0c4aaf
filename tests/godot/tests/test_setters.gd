# Setting a property to the value it has changes nothing: a MocapSkeleton emits no `changed` (so no
# modifier rebuilds its retargeter), a modifier does not rebuild, a receiver does not restart.
# Each test also changes one value for real, to show that what it watches does react.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")


## The settable properties a class binds itself (not its bases'), without groups.
func own_properties(cls: String) -> PackedStringArray:
	var names := PackedStringArray()
	for p in ClassDB.class_get_property_list(cls, true):
		var layout := PROPERTY_USAGE_GROUP | PROPERTY_USAGE_SUBGROUP | PROPERTY_USAGE_CATEGORY
		if p["usage"] & layout == 0 and ClassDB.class_get_property_setter(cls, p["name"]) != "":
			names.append(p["name"])
	return names


## Sets every property of `object` (its class's own) to its current value; a Dictionary to an equal
## copy (the same one handed back may have been edited in place, which counts as a change).
func set_all_to_themselves(object: Object, cls: String) -> void:
	for name in own_properties(cls):
		var value = object.get(name)
		object.set(name, value.duplicate() if value is Dictionary else value)


func mapped_skeleton(skeleton: Skeleton3D) -> MocapSkeleton:
	var mocap := MocapSkeleton.new()
	mocap.auto_map(skeleton)
	check(mocap.calibrate_reference_pose(skeleton), "calibrate_reference_pose (a non-empty calibration)")
	return mocap


func test_mocap_skeleton_set_to_itself_emits_no_changed() -> void:
	var skeleton := Rigs.rotated_humanoid_rig()
	add_child(skeleton)
	var mocap := mapped_skeleton(skeleton)
	for stored_only in ["bone_map", "calibration"]:
		check(stored_only in own_properties("MocapSkeleton"), "%s is among the properties set" % stored_only)
	var changes := record_signal(mocap.changed)
	set_all_to_themselves(mocap, "MocapSkeleton")
	check_eq(changes.size(), 0, "changed emissions after setting every property to its own value")
	# Equal by content is no change either: the same bone again, a second identical auto map.
	mocap.set_target_bone("Hips", mocap.get_target_bone("Hips"))
	mocap.auto_map(skeleton)
	check_eq(changes.size(), 0, "changed emissions after the same target bone and auto map")
	mocap.clear_calibration()
	mocap.clear_calibration()
	check_eq(changes.size(), 1, "clear_calibration() emits changed once, the second call nothing")
	mocap.hips_scale += 0.5
	check_eq(changes.size(), 2, "a real change of hips_scale emits changed")
	mocap.filter_min_cutoff = -1.0 # clamped to its minimum
	mocap.filter_min_cutoff = -2.0 # the same after clamping
	check_eq(changes.size(), 3, "a setter compares the clamped value")
	var shared: Dictionary = mocap.bone_map # the resource's own map, not a copy
	shared["Hips"] = "Spine"
	mocap.bone_map = shared
	check_eq(changes.size(), 4, "the map handed back after an in-place edit counts as a change")


## A take ends when the modifier rebuilds under it ("the modifier was reconfigured"): the recorder
## is the witness of a rebuild.
func test_modifier_and_skeleton_set_to_themselves_do_not_rebuild() -> void:
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	add_child(receiver)
	var skeleton := Rigs.rotated_humanoid_rig()
	add_child(skeleton)
	var modifier := add_modifier(skeleton, receiver, mapped_skeleton(skeleton))
	var recorder := AxisMocapRecorder.new()
	recorder.library_path = "" # nothing saved
	add_child(recorder)
	recorder.modifier = recorder.get_path_to(modifier)
	check(await wait_until(func(): return modifier.has_pose()), "the modifier drives the rig")
	check(recorder.start("setters"), "recording")
	check(await wait_until(func(): return recorder.get_recorded_frames() >= 3), "frames recorded")

	set_all_to_themselves(modifier, "AxisMocapModifier3D")
	set_all_to_themselves(modifier.mocap_skeleton, "MocapSkeleton")
	set_all_to_themselves(recorder, "AxisMocapRecorder")
	var frames := recorder.get_recorded_frames()
	check(await wait_until(func(): return recorder.get_recorded_frames() >= frames + 5 or not recorder.is_recording()),
			"frames after the setters")
	check(recorder.is_recording(), "the take goes on: nothing was rebuilt")

	modifier.mocap_skeleton.hips_scale += 0.5
	check(await wait_until(func(): return not recorder.is_recording()), "a real change rebuilds and ends the take")
	await stop_take(recorder)


func test_receiver_set_to_itself_does_not_restart() -> void:
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	var connected := record_signal(receiver.connected)
	var disconnected := record_signal(receiver.disconnected)
	add_child(receiver)
	check(await wait_until(func(): return receiver.get_xr_tracker_name(0) != ""), "an avatar streams")
	var tracker := XRServer.get_tracker(receiver.get_xr_tracker_name(0))
	check(tracker != null, "the avatar has an XR body tracker")
	for other_file in ["simulator_prop", "command_port"]: # bound outside axis_mocap_receiver.cpp
		check(other_file in own_properties("AxisMocapReceiver"), "%s is among the properties set" % other_file)

	set_all_to_themselves(receiver, "AxisMocapReceiver")
	await wait_frames(5)
	check_eq(disconnected.size(), 0, "disconnected emissions after setting every property to its own value")
	check_eq(connected.size(), 1, "connected emissions (the first connection only)")
	check(XRServer.get_tracker(receiver.get_xr_tracker_name(0)) == tracker, "the XR trackers were not republished")

	receiver.simulator_rate += 1
	check(await wait_until(func(): return connected.size() == 2), "a real change restarts the simulator")
	check_eq(disconnected.size(), 1, "the restart disconnected once")


## What the inspector's range hint of `cls.name` says: {min, max, or_less, or_greater}.
func range_of(cls: String, name: String) -> Dictionary:
	for p in ClassDB.class_get_property_list(cls, true):
		if p["name"] == name and p["hint"] == PROPERTY_HINT_RANGE:
			var parts: PackedStringArray = p["hint_string"].split(",")
			return {"min": float(parts[0]), "max": float(parts[1]), "or_less": "or_less" in parts,
				"or_greater": "or_greater" in parts, "type": p["type"]}
	return {}


## Every range property of every class of the extension keeps what its hint offers: set below
## the minimum (above the maximum) it reads back the minimum (maximum), unless the hint says
## or_less (or_greater), when it keeps the value. So the inspector and a script see one limit.
func test_range_hints_are_what_the_setters_clamp_to() -> void:
	var classes := ["AxisMocapReceiver", "AxisMocapModifier3D", "AxisMocapProp3D", "MocapSkeleton",
		"AxisMocapRecorder", "AxisMocapCalcCsv"]
	var checked := 0
	for cls in classes:
		var object: Object = ClassDB.instantiate(cls)
		for name in own_properties(cls):
			var r := range_of(cls, name)
			if r.is_empty():
				continue
			checked += 1
			var is_int: bool = r["type"] == TYPE_INT
			var margin := 1000.0
			var below: float = r["min"] - margin
			var above: float = r["max"] + margin
			object.set(name, int(below) if is_int else below)
			check_near(float(object.get(name)), below if r["or_less"] else r["min"], 1e-9,
				"%s.%s set to %s (hint %s..%s)" % [cls, name, below, r["min"], r["max"]])
			object.set(name, int(above) if is_int else above)
			check_near(float(object.get(name)), above if r["or_greater"] else r["max"], 1e-9,
				"%s.%s set to %s (hint %s..%s)" % [cls, name, above, r["min"], r["max"]])
		if object is Node:
			object.free()
	check(checked >= 10, "range properties checked: %d" % checked)

	# One avatar index, one simulator: the modifier and the prop offer the same indices, as many as
	# the simulator can send.
	var index := range_of("AxisMocapModifier3D", "avatar_index")
	check_eq(range_of("AxisMocapProp3D", "avatar"), index, "the prop's avatar index range is the modifier's")
	check_eq(range_of("AxisMocapReceiver", "simulator_avatars")["max"], index["max"] + 1,
		"the simulator sends as many avatars as the avatar index range lists")
