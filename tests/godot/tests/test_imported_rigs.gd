# Imported glTF rigs (tests/godot/project/rigs/*.glb, written by tests/godot/rigs/make_rigs.py and
# imported by the editor's import pass in run.sh) driven by AxisMocapModifier3D with an auto-mapped
# MocapSkeleton and every option at its default, fed the test poses (rigs/poses.bvh) by
# `axis-mocap serve` over loopback TCP. Each model is placed and turned somewhere in the world.
#
# The criterion, per rig and pose: each mapped bone's world rotation equals the performer's
# world-space rotation delta, in the character's frame, applied to the bone's reference world
# rotation within 0.5 degrees; the Hips' world position follows the scaled Hips motion within 1 cm.
# Rigs whose rest is not a T-pose (an A-pose, arms hanging) get the automatic T-pose reference:
# there, every limb segment's direction (upper arm, forearm, hand, thigh, shin, finger bones) in
# the model's frame is within 3 degrees of the same segment on the rig's T-pose twin.
extends "res://serve_case.gd"

const POSES := "res://rigs/poses.bvh"
const POSE_NAMES := "res://rigs/poses.txt"
## make_rigs.py builds every rig as the Axis template scaled by this.
const RIG_SIZE := 1.1
## Per case: the file, the character's facing in its model root as make_rigs.py built it (yaw in
## degrees about +Y, 0: facing +Z), the frame the modifier must report, and MocapSkeleton.rig_frame.
## The fifth value: AxisMocapModifier3D.retarget_on_receive_thread (the default, true, except for two
## copies that retarget on the main thread). The last case is the control: the raw skeleton space
## must be visibly wrong on a Blender armature.
const CASES := [
	["blender_mixamo", 0.0, "up +Z, forward -Y (armature rotated, scale 0.01)", MocapSkeleton.RIG_FRAME_AUTO, true],
	["facing_neg_z", 180.0, "up +Y, forward -Z (faces -Z in the model)", MocapSkeleton.RIG_FRAME_AUTO, true],
	["rolls_ue", -90.0, "up +Y, forward -X (faces -X in the model)", MocapSkeleton.RIG_FRAME_AUTO, true],
	["extras_scaled", 0.0, "up +Y, forward +Z (scale 100)", MocapSkeleton.RIG_FRAME_AUTO, true],
	["blender_bonemap", 0.0, "up +Y, forward +Z", MocapSkeleton.RIG_FRAME_AUTO, true],
	["blender_mixamo", 0.0, "up +Z, forward -Y (armature rotated, scale 0.01)", MocapSkeleton.RIG_FRAME_AUTO, false],
	["extras_scaled", 0.0, "up +Y, forward +Z (scale 100)", MocapSkeleton.RIG_FRAME_AUTO, false],
	["blender_mixamo", 0.0, "up +Y, forward +Z (raw skeleton space, scale 0.01)", MocapSkeleton.RIG_FRAME_SKELETON, true],
	# Issue 21's shapes (tests/godot/rigs/make_rigs.py). The sixth value: the T-pose twin a rig
	# whose rest is not a T-pose is measured against.
	["abdomen_scaled", 0.0, "up +Y, forward +Z (scale 100)", MocapSkeleton.RIG_FRAME_AUTO, true],
	["vrm0_custom", 180.0, "up +Y, forward -Z (faces -Z in the model)", MocapSkeleton.RIG_FRAME_AUTO, true],
	["vrm1_helpers", 0.0, "up +Y, forward +Z", MocapSkeleton.RIG_FRAME_AUTO, true],
	["ue_rooted", 0.0, "up +Y, forward +Z", MocapSkeleton.RIG_FRAME_AUTO, true],
	["a_pose_twin", 0.0, "up +Y, forward +Z", MocapSkeleton.RIG_FRAME_AUTO, true],
	["a_pose", 0.0, "up +Y, forward +Z", MocapSkeleton.RIG_FRAME_AUTO, true, "a_pose_twin"],
	["arms_down_mixamo", 0.0, "up +Z, forward -Y (armature rotated, scale 0.01)", MocapSkeleton.RIG_FRAME_AUTO, true, "blender_mixamo"],
]
## The reference each shape must report (AxisMocapModifier3D.detected_reference); the others: the rest.
const REFERENCES := {
	"a_pose": "automatic T-pose (rest is an A-pose, arms 56° down)",
	"arms_down_mixamo": "automatic T-pose (rest is arms down 79°)",
}
## The humanoid table the import keeps for a rig (addons/axis_mocap/editor/vrm_humanoid_import.gd).
## (The import dock's BoneMap of blender_bonemap: addons/axis_mocap/editor/bone_map_import.gd.)
const TABLES := {"vrm0_custom": "VRM 0.x humanBones", "vrm1_helpers": "VRM 1.0 humanBones",
		"blender_bonemap": "BoneMap (import dock)"}
## Limb segments, as Axis bone pairs: from a joint to the next one down the chain ("" for a finger's
## last bone: to its first child, the tip).
const SEGMENTS := [
	["Arm", "ForeArm"], ["ForeArm", "Hand"], ["Hand", "HandMiddle1"], ["UpLeg", "Leg"], ["Leg", "Foot"],
	["HandThumb1", "HandThumb2"], ["HandThumb2", "HandThumb3"], ["HandThumb3", ""],
	["HandIndex1", "HandIndex2"], ["HandIndex2", "HandIndex3"], ["HandIndex3", ""],
	["HandMiddle1", "HandMiddle2"], ["HandMiddle2", "HandMiddle3"], ["HandMiddle3", ""],
	["HandRing1", "HandRing2"], ["HandRing2", "HandRing3"], ["HandRing3", ""],
	["HandPinky1", "HandPinky2"], ["HandPinky2", "HandPinky3"], ["HandPinky3", ""],
]
## Source bones that tell the poses apart.
const SIGNATURE_BONES := [0, 4, 8, 12, 15, 37, 44]

var receiver: AxisMocapReceiver
var rows: Array = [] # per pose row: PackedFloat32Array of channel values
var pose_names: PackedStringArray


func load_poses() -> void:
	var text := FileAccess.get_file_as_string(POSES)
	var motion := text.substr(text.find("MOTION"))
	var lines := motion.split("\n", false)
	for i in range(3, lines.size()):
		rows.append(PackedFloat32Array(Array(lines[i].split(" ", false)).map(func(v): return float(v))))
	for line in FileAccess.get_file_as_string(POSE_NAMES).split("\n", false):
		if not line.begins_with("#"):
			pose_names.append(line)


## Local rotation of a source bone in a row (6 channels per joint: X Y Z position, Y X Z rotation).
func row_rotation(row: int, bone: int) -> Quaternion:
	var v: PackedFloat32Array = rows[row]
	var k := bone * 6 + 3
	return (Quaternion(Vector3.UP, deg_to_rad(v[k])) * Quaternion(Vector3.RIGHT, deg_to_rad(v[k + 1]))
			* Quaternion(Vector3.BACK, deg_to_rad(v[k + 2])))


## The row the receiver shows now, or -1.
func current_row() -> int:
	var best := -1
	var best_error := 0.05
	for r in rows.size():
		var worst := 0.0
		for b in SIGNATURE_BONES:
			worst = maxf(worst, angle_deg(receiver.get_bone_transform(0, b).basis.get_rotation_quaternion(), row_rotation(r, b)))
		if worst < best_error:
			best = r
			best_error = worst
	return best


func instance_rig(rig_name: String, index: int) -> Node3D:
	var scene: PackedScene = load("res://rigs/%s.glb" % rig_name)
	if scene == null:
		return null
	var model: Node3D = scene.instantiate()
	add_child(model)
	# Somewhere in the world, turned about a tilted axis: the motion must not depend on it.
	model.global_transform = Transform3D(Basis(Vector3(0.3, 1.0, 0.2).normalized(), deg_to_rad(37.0 + 50.0 * index)),
			Vector3(3.0 * index, 0.5, -2.0))
	return model


func find_skeleton(model: Node) -> Skeleton3D:
	var found := model.find_children("*", "Skeleton3D", true, false)
	return found[0] if found.size() > 0 else null


## Each limb segment's direction in the model's own frame, on the pose the skeleton shows (both
## sides, SEGMENTS order); Vector3.ZERO for a segment the rig does not have.
func segment_directions(model: Node3D, skeleton: Skeleton3D, mocap: MocapSkeleton) -> Array:
	var out := []
	var to_model := skeleton.global_transform
	var model_inverse := model.global_basis.orthonormalized().inverse()
	for side in ["Left", "Right"]:
		for segment in SEGMENTS:
			var a := skeleton.find_bone(mocap.get_target_bone(side + segment[0]))
			var b := -1
			if segment[1] != "":
				b = skeleton.find_bone(mocap.get_target_bone(side + segment[1]))
			elif a >= 0 and skeleton.get_bone_children(a).size() > 0:
				b = skeleton.get_bone_children(a)[0]
			if a < 0 or b < 0:
				out.append(Vector3.ZERO)
				continue
			var from := (to_model * skeleton.get_bone_global_pose(a)).origin
			var to := (to_model * skeleton.get_bone_global_pose(b)).origin
			out.append((model_inverse * (to - from)).normalized())
	return out


## Worst bone error (degrees, bone name) and Hips error (cm) on the frame the receiver shows.
func measure(model: Node3D, skeleton: Skeleton3D, mocap: MocapSkeleton, yaw_deg: float, hips_reference: Vector3) -> Array:
	var world := skeleton.global_transform
	var frame := model.global_basis.get_rotation_quaternion() * Quaternion(Vector3.UP, deg_to_rad(yaw_deg))
	var axis_names := AxisMocapReceiver.get_bone_names(receiver.skeleton_kind)
	var worst := 0.0
	var worst_bone := ""
	for s in axis_names.size():
		var target := mocap.get_target_bone(axis_names[s])
		if target.is_empty():
			continue
		var j := skeleton.find_bone(target)
		var actual := (world * skeleton.get_bone_global_pose(j)).basis.get_rotation_quaternion()
		var reference := (world * skeleton.get_bone_global_rest(j)).basis.get_rotation_quaternion()
		var delta := receiver.get_bone_global_transform(0, s).basis.get_rotation_quaternion()
		var expected := frame * delta * frame.inverse() * reference
		var e := angle_deg(actual, expected)
		if e >= worst:
			worst = e
			worst_bone = target
	var hips := skeleton.find_bone(mocap.get_target_bone("Hips"))
	var motion := receiver.get_bone_global_transform(0, 0).origin - hips_reference
	var expected_hips := world * skeleton.get_bone_global_rest(hips).origin + frame * (motion * RIG_SIZE) * model.global_basis.get_scale().x
	var hips_cm := (world * skeleton.get_bone_global_pose(hips).origin).distance_to(expected_hips) * 100.0
	return [worst, worst_bone, hips_cm]


func test_imported_rigs_follow_the_performer_in_their_own_frame() -> void:
	if not FileAccess.file_exists(cli()):
		skip("bin/axis-mocap is not built")
		return
	if not ResourceLoader.exists("res://rigs/blender_mixamo.glb"):
		skip("the rigs are not imported (run.sh runs `godot --headless --import` first)")
		return
	load_poses()
	check(rows.size() >= 10 and rows.size() == pose_names.size(), "%d poses, %d names" % [rows.size(), pose_names.size()])
	var hips_reference := Vector3(rows[0][0], rows[0][1], rows[0][2]) * 0.01 # the T-pose row

	var port := free_tcp_port()
	var pid := serve(PackedStringArray(["serve", "--tcp", str(port), "--host", "127.0.0.1",
			"--bvh", ProjectSettings.globalize_path(POSES), "--rate", "60"]))
	check(pid > 0, "serve started")
	receiver = AxisMocapReceiver.new()
	receiver.host = "127.0.0.1"
	receiver.port = port
	receiver.reconnect_interval = 0.1
	add_child(receiver)

	var rigs := []
	var index := 0
	for case in CASES:
		var rig_name: String = case[0]
		var model := instance_rig(rig_name, index)
		index += 1
		if not check(model != null, "%s.glb loads as a scene" % rig_name):
			continue
		var skeleton := find_skeleton(model)
		if not check(skeleton != null, "%s has a Skeleton3D" % rig_name):
			continue
		var mocap := MocapSkeleton.new()
		mocap.rig_frame = case[3]
		var mapped: Dictionary = mocap.auto_map(skeleton)
		print("%s: %d Axis bones mapped with defaults (%d from the file's table, %d by name, %d by structure)" %
				[rig_name, mapped["mapped"], mapped["from_table"], mapped["by_name"], mapped["by_structure"]])
		check(mapped["mapped"] >= 45, "%s: %d Axis bones mapped" % [rig_name, mapped["mapped"]])
		check_eq(mapped["table"], TABLES.get(rig_name, ""), "%s: the humanoid table used" % rig_name)
		check_eq(mapped["decisions"].size(), 59, "%s: a decision for every Axis bone" % rig_name)
		check(mocap.validate(skeleton).is_empty(), "%s: mapping valid: %s" % [rig_name, str(mocap.validate(skeleton))])
		var modifier := add_modifier(skeleton, receiver, mocap)
		modifier.retarget_on_receive_thread = case[4]
		var rig := {"name": rig_name, "case": case, "model": model, "skeleton": skeleton, "mocap": mocap,
				"modifier": modifier, "yaw": case[1], "last_row": -1, "results": {}, "passes": [0, 0],
				"directions": {}, "twin": case[5] if case.size() > 5 else ""}
		rigs.append(rig)
		# Bone poses after the modifiers are readable only while the skeleton reports its update.
		skeleton.skeleton_updated.connect(func():
			var row := current_row()
			# The same pose before and after this pass: the modifier's frame was that pose too.
			var stable: bool = row >= 0 and row == rig["last_row"]
			rig["last_row"] = row
			if stable and not rig["results"].has(row) and modifier.has_pose():
				rig["results"][row] = measure(model, skeleton, mocap, rig["yaw"], hips_reference)
				rig["directions"][row] = segment_directions(model, skeleton, mocap)
				rig["passes"][1 if modifier.is_retargeted_on_receive_thread() else 0] += 1)

	var all_seen := func() -> bool:
		for rig in rigs:
			if rig["results"].size() < rows.size():
				return false
		return true
	check(await wait_until(all_seen, 30.0), "every pose was shown on every rig")

	var worst_all := 0.0
	for rig in rigs:
		var rig_name: String = rig["name"]
		var control: bool = rig["case"][3] == MocapSkeleton.RIG_FRAME_SKELETON
		if control:
			rig_name += " (raw skeleton space)"
		var threaded: bool = rig["case"][4]
		if not threaded:
			rig_name += " (main thread)"
		# Which path posed the measured frames: the receive thread's once the setup held still.
		var passes: Array = rig["passes"]
		print("%s: %d poses measured from the main thread's retarget, %d from the receive thread's" %
				[rig_name, passes[0], passes[1]])
		if threaded:
			check(passes[1] >= rows.size() - 2, "%s: measured on the receive thread's path (%s)" % [rig_name, str(passes)])
		else:
			check_eq(passes[1], 0, "%s: never the receive thread" % rig_name)
		check_eq(rig["modifier"].detected_rig_frame, rig["case"][2], "%s: detected frame" % rig_name)
		if rig["name"] == "blender_bonemap":
			var skeleton: Skeleton3D = rig["skeleton"]
			check(skeleton.find_bone("Hips") >= 0 and skeleton.find_bone("mixamorig_Hips") < 0,
					"blender_bonemap went through Godot's retarget (bones renamed to the profile)")
		var results: Dictionary = rig["results"]
		check(results.size() >= 20, "%s: %d poses measured" % [rig_name, results.size()])
		if not control:
			check_eq(rig["modifier"].detected_reference,
					REFERENCES.get(rig["name"], "rest (rest is a T-pose, arms 0° off)"), "%s: reference" % rig_name)
		if rig["twin"] != "":
			# Rest not a T-pose: every limb segment against the T-pose twin's, pose by pose.
			var twin: Dictionary = {}
			for other in rigs:
				if other["name"] == rig["twin"] and other["case"][3] == MocapSkeleton.RIG_FRAME_AUTO and other["twin"] == "":
					twin = other
					break
			if not check(not twin.is_empty(), "%s: twin %s measured" % [rig_name, rig["twin"]]):
				continue
			var worst_segment := 0.0
			var segments := 0
			for row in rig["directions"]:
				var mine: Array = rig["directions"][row]
				var theirs: Array = twin["directions"].get(row, [])
				check_eq(mine.size(), theirs.size(), "%s / %s: segments" % [rig_name, pose_names[row]])
				var worst_pose := 0.0
				for k in mini(mine.size(), theirs.size()):
					if mine[k] == Vector3.ZERO or theirs[k] == Vector3.ZERO:
						check(mine[k] == theirs[k], "%s: segment %d on both or neither" % [rig_name, k])
						continue
					worst_pose = maxf(worst_pose, rad_to_deg(mine[k].angle_to(theirs[k])))
					segments = maxi(segments, k + 1)
				print("%s / %s: worst limb segment %.5f deg off the T-pose twin %s" % [rig_name, pose_names[row], worst_pose, rig["twin"]])
				check(worst_pose < 3.0, "%s / %s: worst limb segment %.4f deg off the twin" % [rig_name, pose_names[row], worst_pose])
				worst_segment = maxf(worst_segment, worst_pose)
			check(segments >= 40, "%s: %d limb segments compared" % [rig_name, segments])
			print("%s: worst limb segment over all poses %.5f deg off the T-pose twin" % [rig_name, worst_segment])
			continue
		var worst_rig := 0.0
		for row in results:
			var r: Array = results[row]
			print("%s / %s: worst bone %.5f deg (%s), hips %.5f cm" % [rig_name, pose_names[row], r[0], r[1], r[2]])
			if not control:
				check(r[0] < 0.5, "%s / %s: worst bone %.4f deg (%s)" % [rig_name, pose_names[row], r[0], r[1]])
				check(r[2] < 1.0, "%s / %s: hips off by %.4f cm" % [rig_name, pose_names[row], r[2]])
			worst_rig = maxf(worst_rig, r[0])
		print("%s: worst bone over all poses %.5f deg" % [rig_name, worst_rig])
		if control:
			check(worst_rig > 45.0, "the raw skeleton space turns a Blender armature's motion (%.1f deg off)" % worst_rig)
		else:
			worst_all = maxf(worst_all, worst_rig)
	print("imported rigs: worst bone over all rigs and poses %.5f deg" % worst_all)


func test_unmapped_and_disabled_bones_keep_the_animation() -> void:
	if not ResourceLoader.exists("res://rigs/extras_scaled.glb"):
		skip("the rigs are not imported (run.sh runs `godot --headless --import` first)")
		return
	var model := instance_rig("extras_scaled", 1)
	var skeleton := find_skeleton(model)
	receiver = AxisMocapReceiver.new()
	receiver.simulate = true
	add_child(receiver)
	var mocap := MocapSkeleton.new()
	mocap.auto_map(skeleton)
	mocap.enable_left_hand = false
	check_eq(mocap.get_target_bone("LeftForeArm"), "LeftLowerArm", "LeftForeArm -> LeftLowerArm")
	check_eq(mocap.get_target_bone("LeftHandIndex1"), "LeftIndexProximal", "LeftHandIndex1 -> LeftIndexProximal")
	for bone in ["Tail", "LeftUpperArmTwist", "LeftEye", "Root"]:
		check(not mocap.get_bone_map().values().has(bone), "%s is not mapped" % bone)
	var modifier := add_modifier(skeleton, receiver, mocap)

	# An animation on an unmapped tail, an unmapped twist bone inside the arm chain, and a finger
	# of the disabled left hand.
	var animated := {"Tail": Quaternion(Vector3(1, 0, 0), 0.7), "LeftUpperArmTwist": Quaternion(Vector3(0, 1, 0), 0.9),
			"LeftIndexProximal": Quaternion(Vector3(0, 0, 1), -1.1)}
	var animation := Animation.new()
	animation.length = 1.0
	animation.loop_mode = Animation.LOOP_LINEAR
	for bone in animated:
		var track := animation.add_track(Animation.TYPE_ROTATION_3D)
		animation.track_set_path(track, NodePath("%s:%s" % [model.get_path_to(skeleton), bone]))
		animation.rotation_track_insert_key(track, 0.0, animated[bone])
	var library := AnimationLibrary.new()
	library.add_animation("pose", animation)
	var player := AnimationPlayer.new()
	model.add_child(player)
	player.root_node = player.get_path_to(model)
	player.add_animation_library("", library)
	player.play("pose")

	await wait_until(func(): return receiver.get_avatars().size() > 0)
	await wait_until(func(): return receiver.get_avatars()[0]["last_frame_index"] >= 20)
	receiver.stop() # the newest frame stays readable: the skeleton and the receiver agree
	var poses: Dictionary = await capture(skeleton)
	check(modifier.has_pose(), "modifier has a pose")
	for bone in animated:
		var j := skeleton.find_bone(bone)
		check_rotation(poses[j][1].basis.get_rotation_quaternion(), animated[bone], 0.01, "%s keeps the animation" % bone)
	# A driven bone below the animated twist bone still gets the performer's world rotation.
	var frame := model.global_basis.get_rotation_quaternion()
	var lower := skeleton.find_bone("LeftLowerArm")
	var world := skeleton.global_transform
	var expected := (frame * receiver.get_bone_global_transform(0, 38).basis.get_rotation_quaternion() * frame.inverse()
			* (world * skeleton.get_bone_global_rest(lower)).basis.get_rotation_quaternion())
	check_rotation((world * poses[lower][0]).basis.get_rotation_quaternion(), expected, 0.5,
			"LeftLowerArm below the animated twist bone")
	check_eq(AxisMocapReceiver.get_bone_names(receiver.skeleton_kind)[38], "LeftForeArm", "bone 38 is LeftForeArm")

	# Reset instead: the undriven bones show the reference (rest) pose.
	modifier.reset_undriven_bones = true
	poses = await capture(skeleton)
	for bone in animated:
		var j := skeleton.find_bone(bone)
		check_rotation(poses[j][1].basis.get_rotation_quaternion(), skeleton.get_bone_rest(j).basis.get_rotation_quaternion(),
				0.01, "%s reset to the reference pose" % bone)


func test_auto_map_report_says_how_each_bone_was_mapped() -> void:
	if not ResourceLoader.exists("res://rigs/abdomen_scaled.glb"):
		skip("the rigs are not imported (run.sh runs `godot --headless --import` first)")
		return
	var skeleton := find_skeleton(instance_rig("abdomen_scaled", 0))
	var mocap := MocapSkeleton.new()
	var report: Dictionary = mocap.auto_map(skeleton)
	check_eq(mocap.get_target_bone("Spine"), "Abdomen", "Spine -> Abdomen")
	check_eq(mocap.get_target_bone("Spine1"), "Torso", "Spine1 -> Torso")
	check_eq(mocap.get_target_bone("LeftHandIndex3"), "Index4.L", "the last phalanx is Index4.L, its _end the tip")
	# What the mapping table shows under its buttons (addons/axis_mocap/editor/mapping_model.gd).
	var text: String = load("res://addons/axis_mocap/editor/mapping_model.gd").describe_auto_map(report)
	print(text.get_slice("\n", 0))
	for line in ["Auto-map: 50 bones mapped (18 by name, 32 by structure).",
			"By structure: Spine -> Abdomen (1st of 3 bones between the hips and the neck)",
			"By structure: LeftHandIndex1 -> Index2.L (1st bone of the left Index finger from the hand (numbered 2))",
			"Left out: LeftInHandIndex (the rig's finger has no metacarpal; its motion goes to the finger)",
			"Not mapped: Index4.L_end (a tip (the name says end / tip / nub), never a phalanx)"]:
		check(text.contains(line), "the report says: %s\n%s" % [line, text])


func test_reference_pose_is_shown_and_can_be_overridden() -> void:
	if not ResourceLoader.exists("res://rigs/a_pose.glb"):
		skip("the rigs are not imported (run.sh runs `godot --headless --import` first)")
		return
	receiver = AxisMocapReceiver.new()
	receiver.simulate = true
	add_child(receiver)
	var skeleton := find_skeleton(instance_rig("a_pose", 0))
	var mocap := MocapSkeleton.new()
	mocap.auto_map(skeleton)
	var modifier := add_modifier(skeleton, receiver, mocap)
	var shows := func(text: String) -> bool:
		return await wait_until(func(): return modifier.detected_reference == text)
	check(await shows.call("automatic T-pose (rest is an A-pose, arms 56° down)"),
			"default on an A-pose: %s" % modifier.detected_reference)
	mocap.reference_pose = MocapSkeleton.REFERENCE_REST
	check(await shows.call("rest (chosen; rest is an A-pose, arms 56° down)"), "rest: %s" % modifier.detected_reference)
	mocap.reference_pose = MocapSkeleton.REFERENCE_AUTOMATIC_T_POSE
	check(await shows.call("automatic T-pose (chosen; rest is an A-pose, arms 56° down)"),
			"automatic: %s" % modifier.detected_reference)
	# "Rig pose as reference" on the rig's own rest: that pose (the A-pose) is the reference under
	# Auto and Calibrated; the automatic T-pose override still wins.
	check(mocap.calibrate_reference_pose(skeleton), "calibrate_reference_pose")
	check(await shows.call("automatic T-pose (chosen; rest is an A-pose, arms 56° down)"),
			"automatic over a calibration: %s" % modifier.detected_reference)
	mocap.reference_pose = MocapSkeleton.REFERENCE_AUTO
	check(await shows.call("calibrated"), "auto with a calibration: %s" % modifier.detected_reference)
	# Calibrate (performer) with the rig left at its rest: the automatic T-pose stays the rig's.
	mocap.clear_calibration()
	await wait_until(func(): return receiver.get_avatars().size() > 0)
	check(await shows.call("automatic T-pose (rest is an A-pose, arms 56° down)"), "cleared: %s" % modifier.detected_reference)
	check(modifier.calibrate(), "calibrate with the simulated performer")
	check(mocap.is_calibrated(), "calibrated")
	check(await shows.call("automatic T-pose (rest is an A-pose, arms 56° down)"),
			"calibrating a rig at its rest keeps the automatic T-pose: %s" % modifier.detected_reference)
