# The mapping inspector's logic, driven through its API (no UI): auto-map and every table edit go
# through the undo system as single steps, validation reports missing, doubly used and
# out-of-order bones, and calibration is undoable too. The editor uses EditorUndoRedoManager;
# here the same MappingActions run on a plain UndoRedo, which has the same property API.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")

const MappingActions := preload("res://addons/axis_mocap/editor/mapping_actions.gd")
const MappingModel := preload("res://addons/axis_mocap/editor/mapping_model.gd")


var _undo: UndoRedo  # an Object, not reference-counted: freed with the test


func _setup() -> Array:
	var skeleton := Rigs.profile_rig()
	add_child(skeleton)
	_undo = UndoRedo.new()
	return [skeleton, MocapSkeleton.new(), _undo, MappingActions.new(_undo)]


func _exit_tree() -> void:
	if _undo != null:
		_undo.free()
		_undo = null


func _problem_matching(problems: PackedStringArray, fragment: String) -> String:
	for p in problems:
		if p.to_lower().contains(fragment.to_lower()):
			return p
	return ""


func test_auto_map_is_one_undo_step() -> void:
	var s := _setup()
	var skeleton: Skeleton3D = s[0]
	var mocap: MocapSkeleton = s[1]
	var undo: UndoRedo = s[2]
	var actions: MappingActions = s[3]

	var report := actions.apply_auto_map(mocap, skeleton, 0)
	var map: Dictionary = mocap.bone_map
	check_eq(undo.get_history_count(), 1, "auto-map is one undo step")
	check_eq(int(report.mapped), map.size(), "report counts the entries of bone_map")
	var expected := {
		"Hips": "Hips", "LeftArm": "LeftUpperArm", "RightForeArm": "RightLowerArm",
		"LeftUpLeg": "LeftUpperLeg", "RightLeg": "RightLowerLeg", "RightFoot": "RightFoot",
		"Head": "Head", "LeftHand": "LeftHand", "LeftHandIndex1": "LeftIndexProximal",
	}
	for axis_bone: String in expected:
		check_eq(String(map.get(axis_bone, "")), expected[axis_bone], "auto-map of %s" % axis_bone)
	check(MappingModel.problems(mocap, skeleton).is_empty(),
			"a humanoid rig maps without problems: %s" % str(MappingModel.problems(mocap, skeleton)))
	check(MappingModel.duplicate_targets(mocap).is_empty(), "no target bone used twice")

	var mapped := map.duplicate()
	undo.undo()
	check(mocap.bone_map.is_empty(), "undo empties the map again")
	check(not _problem_matching(MappingModel.problems(mocap, skeleton), "Hips").is_empty(),
			"with nothing mapped, the required Hips is reported")
	undo.redo()
	check_eq(mocap.bone_map, mapped, "redo restores the auto-mapped bones")


func test_row_edits_and_validation() -> void:
	var s := _setup()
	var skeleton: Skeleton3D = s[0]
	var mocap: MocapSkeleton = s[1]
	var undo: UndoRedo = s[2]
	var actions: MappingActions = s[3]
	actions.apply_auto_map(mocap, skeleton, 0)

	# A bone used twice.
	actions.set_target_bone(mocap, "LeftForeArm", "LeftUpperArm")
	var dups := MappingModel.duplicate_targets(mocap)
	check(dups.has("LeftUpperArm"), "LeftUpperArm is flagged as used twice")
	if dups.has("LeftUpperArm"):
		var users: Array = dups["LeftUpperArm"]
		users.sort()
		check_eq(users, ["LeftArm", "LeftForeArm"], "both Axis bones using it are listed")
	check(not _problem_matching(MappingModel.problems(mocap, skeleton), "twice").is_empty(),
			"validate() reports the doubly used bone")
	undo.undo()
	check_eq(mocap.get_target_bone("LeftForeArm"), "LeftLowerArm", "undo restores the row")
	check(MappingModel.problems(mocap, skeleton).is_empty(), "and the problem is gone")

	# Upper and lower arm swapped: the forearm's target is no longer below the arm's.
	actions.set_target_bone(mocap, "LeftArm", "LeftLowerArm")
	actions.set_target_bone(mocap, "LeftForeArm", "LeftUpperArm")
	check(MappingModel.duplicate_targets(mocap).is_empty(), "a swap uses no bone twice")
	check(not _problem_matching(MappingModel.problems(mocap, skeleton), "parent order").is_empty(),
			"validate() reports the broken parent order: %s" % str(MappingModel.problems(mocap, skeleton)))

	# A row set to (none) removes the entry; a required bone left out is reported.
	actions.set_target_bone(mocap, "Hips", "")
	check(not mocap.bone_map.has("Hips"), "(none) removes the entry")
	check(not _problem_matching(MappingModel.problems(mocap, skeleton), "Hips").is_empty(), "unmapped Hips is reported")

	# A name the rig does not have.
	actions.set_target_bone(mocap, "Head", "NoSuchBone")
	check_eq(MappingModel.missing_targets(mocap, skeleton), PackedStringArray(["NoSuchBone"]), "missing target found")
	check(not _problem_matching(MappingModel.problems(mocap, skeleton), "NoSuchBone").is_empty(), "and reported")

	# auto-map, then four edits (the undone one was replaced by the next edit).
	check_eq(undo.get_history_count(), 5, "one undo step per edit")
	for i in 4:
		undo.undo()
	check(MappingModel.problems(mocap, skeleton).is_empty(), "undoing every edit gives a valid mapping back")


func test_clear_and_undo_keep_history_intact() -> void:
	var s := _setup()
	var skeleton: Skeleton3D = s[0]
	var mocap: MocapSkeleton = s[1]
	var undo: UndoRedo = s[2]
	var actions: MappingActions = s[3]
	actions.apply_auto_map(mocap, skeleton, 0)
	var mapped: Dictionary = mocap.bone_map.duplicate()
	actions.clear_mapping(mocap)
	check(mocap.bone_map.is_empty(), "clear empties the map")
	undo.undo()
	check_eq(mocap.bone_map, mapped, "undo of clear restores the map")
	undo.undo()
	check(mocap.bone_map.is_empty(), "undo of auto-map empties it")
	undo.redo()
	# clear_mapping() clears in place; the auto-map step must not have been emptied with it.
	check_eq(mocap.bone_map, mapped, "redo of auto-map still has every bone")
	undo.redo()
	check(mocap.bone_map.is_empty(), "redo of clear empties it")


func test_bone_groups_cover_the_axis_skeleton() -> void:
	var groups := MappingModel.axis_bone_groups()
	check_eq(groups.size(), 3, "body, left hand, right hand")
	var all := {}
	var total := 0
	for g: Array in groups:
		for b in (g[1] as PackedStringArray):
			all[b] = g[0]
			total += 1
	check_eq(total, 59, "59 rows")
	check_eq(all.size(), 59, "no bone in two groups")
	check_eq(String(groups[0][0]), "Body", "body first")
	check_eq(String(all.get("Hips", "")), "Body", "Hips in the body group")
	check_eq(String(all.get("LeftHandThumb1", "")), "Left hand", "left thumb in the left hand group")
	check_eq(String(all.get("RightHandPinky3", "")), "Right hand", "right pinky in the right hand group")
	check_eq(MappingModel.summary(MocapSkeleton.new()), {"mapped": 0, "total": 59}, "summary of an empty map")


func test_calibrate_is_undoable() -> void:
	var s := _setup()
	var skeleton: Skeleton3D = s[0]
	var mocap: MocapSkeleton = s[1]
	var undo: UndoRedo = s[2]
	var actions: MappingActions = s[3]
	actions.apply_auto_map(mocap, skeleton, 0)
	var receiver := AxisMocapReceiver.new()
	receiver.autostart = false
	receiver.simulate = true
	add_child(receiver)
	var modifier := AxisMocapModifier3D.new()
	skeleton.add_child(modifier)
	modifier.receiver = modifier.get_path_to(receiver)
	modifier.mocap_skeleton = mocap

	# No frame yet: calibration fails and leaves no undo step.
	check(not actions.calibrate(mocap, modifier, receiver, 0, skeleton), "no frame, no calibration")
	check_eq(undo.get_history_count(), 1, "a failed calibration adds no undo step")
	check(not mocap.is_calibrated(), "still uncalibrated")

	receiver.start()
	check(await wait_until(func() -> bool: return not receiver.get_avatars().is_empty(), 5.0), "the simulator's avatar appears")
	check(actions.calibrate(mocap, modifier, receiver, 0, skeleton), "calibration with a frame succeeds")
	check(mocap.is_calibrated(), "calibrated")
	check_eq(undo.get_history_count(), 2, "one undo step")
	undo.undo()
	check(not mocap.is_calibrated(), "undo forgets the calibration")
	undo.redo()
	check(mocap.is_calibrated(), "redo restores it")
	actions.clear_calibration(mocap)
	check(not mocap.is_calibrated(), "reset")
	receiver.stop()


func test_rig_pose_as_reference_is_undoable() -> void:
	var s := _setup()
	var skeleton: Skeleton3D = s[0]
	var mocap: MocapSkeleton = s[1]
	var undo: UndoRedo = s[2]
	var actions: MappingActions = s[3]
	actions.apply_auto_map(mocap, skeleton, 0)
	check(not actions.calibrate_reference_pose(mocap, null), "no skeleton, no reference")
	check_eq(undo.get_history_count(), 1, "and no undo step")
	skeleton.set_bone_pose_rotation(skeleton.find_bone("LeftUpperArm"), Quaternion(Vector3.BACK, 0.5))
	check(actions.calibrate_reference_pose(mocap, skeleton), "the posed rig becomes the reference")
	check(mocap.is_calibrated(), "calibrated")
	var data: PackedFloat32Array = mocap.calibration
	undo.undo()
	check(not mocap.is_calibrated(), "undo")
	undo.redo()
	check_eq(mocap.calibration, data, "redo restores the same data")
