# AxisMocapModifier3D + MocapSkeleton: retargeted poses on Skeleton3D rigs, influence, active.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")

var receiver: AxisMocapReceiver


func setup_scene(skeleton: Skeleton3D, mocap: MocapSkeleton) -> AxisMocapModifier3D:
	receiver = AxisMocapReceiver.new()
	receiver.name = "Receiver"
	receiver.simulate = true
	add_child(receiver)
	add_child(skeleton)
	var modifier := add_modifier(skeleton, receiver, mocap)
	return modifier


## Lets the stream run, then freezes it (stop() keeps the newest frame readable) so that the
## skeleton and the receiver can be compared on exactly the same frame.
func run_then_freeze(frames: int) -> void:
	await wait_until(func(): return receiver.get_avatars().size() > 0)
	await wait_until(func(): return receiver.get_avatars()[0]["last_frame_index"] >= frames)
	receiver.stop()


func test_axis_rig_matches_source_pose() -> void:
	var skeleton := Rigs.axis_rig()
	var mocap := MocapSkeleton.new()
	mocap.hips_mode = MocapSkeleton.HIPS_ON
	var modifier := setup_scene(skeleton, mocap)
	var mapped: Dictionary = mocap.auto_map(skeleton)
	check_eq(mapped["mapped"], 59, "every Axis bone maps onto the Axis-named rig")
	check(mocap.validate(skeleton).is_empty(), "no validation problems: %s" % str(mocap.validate(skeleton)))
	await run_then_freeze(20)
	var poses: Dictionary = await capture(skeleton)
	check(modifier.has_pose(), "modifier has a pose")
	check_eq(poses.size(), 59, "captured every bone")
	var moved := false
	for i in poses.size():
		var expected := receiver.get_bone_global_transform(0, i)
		var actual: Transform3D = poses[i][0]
		check_rotation(actual.basis.get_rotation_quaternion(), expected.basis.get_rotation_quaternion(), 0.05,
				"bone %s global rotation" % skeleton.get_bone_name(i))
		check(actual.origin.distance_to(expected.origin) < 1e-3,
				"bone %s global position %s, expected %s" % [skeleton.get_bone_name(i), actual.origin, expected.origin])
		if angle_deg(actual.basis.get_rotation_quaternion(), Quaternion()) > 1.0:
			moved = true
	check(moved, "the pose is not the rest pose")


func test_rotated_rests_keep_world_motion() -> void:
	var skeleton := Rigs.rotated_humanoid_rig()
	var mocap := MocapSkeleton.new()
	setup_scene(skeleton, mocap)
	var mapped: Dictionary = mocap.auto_map(skeleton)
	check(mapped["mapped"] >= 18, "auto_map found the profile names (%d)" % mapped["mapped"])
	check_eq(mocap.get_target_bone("LeftArm"), "LeftUpperArm", "LeftArm -> LeftUpperArm")
	check_eq(mocap.get_target_bone("RightUpLeg"), "RightUpperLeg", "RightUpLeg -> RightUpperLeg")
	check_eq(mocap.get_target_bone("Hips"), "Hips", "Hips -> Hips")
	await run_then_freeze(30)
	var poses: Dictionary = await capture(skeleton)
	var names := AxisMocapReceiver.get_bone_names(AxisMocapReceiver.SKELETON_AXIS_STUDIO)
	var checked := 0
	for s in names.size():
		var target_name := mocap.get_target_bone(names[s])
		if target_name == "":
			continue
		var j := skeleton.find_bone(target_name)
		# World motion of the performer's bone, applied on top of the rig's own rest orientation.
		var expected: Quaternion = receiver.get_bone_global_transform(0, s).basis.get_rotation_quaternion() \
				* Rigs.global_rest_rotation(skeleton, j)
		var actual: Transform3D = poses[j][0]
		check_rotation(actual.basis.get_rotation_quaternion(), expected, 0.05, "%s <- %s" % [target_name, names[s]])
		checked += 1
	check(checked >= 18, "checked %d mapped bones" % checked)


func test_influence_half_blends_from_rest() -> void:
	var skeleton := Rigs.rotated_humanoid_rig()
	var mocap := MocapSkeleton.new()
	var modifier := setup_scene(skeleton, mocap)
	mocap.auto_map(skeleton)
	await run_then_freeze(25)
	var full: Dictionary = await capture(skeleton)
	modifier.influence = 0.5
	var half: Dictionary = await capture(skeleton)
	var moved := 0
	for j in skeleton.get_bone_count():
		var rest := skeleton.get_bone_rest(j).basis.get_rotation_quaternion()
		var full_local: Quaternion = full[j][1].basis.get_rotation_quaternion()
		var half_local: Quaternion = half[j][1].basis.get_rotation_quaternion()
		check_rotation(half_local, rest.slerp(full_local, 0.5), 0.05, "bone %s at influence 0.5" % skeleton.get_bone_name(j))
		if angle_deg(rest, full_local) > 2.0:
			moved += 1
			check_near(angle_deg(rest, half_local), angle_deg(rest, full_local) * 0.5, 0.05,
					"bone %s half way" % skeleton.get_bone_name(j))
	check(moved >= 5, "enough bones moved to tell (%d)" % moved)


func test_inactive_modifier_leaves_rest_pose() -> void:
	var skeleton := Rigs.axis_rig()
	var mocap := MocapSkeleton.new()
	var modifier := setup_scene(skeleton, mocap)
	mocap.auto_map(skeleton)
	modifier.active = false
	await run_then_freeze(10)
	var poses: Dictionary = await capture_or_rest(skeleton)
	for j in skeleton.get_bone_count():
		check(poses[j][1].is_equal_approx(skeleton.get_bone_rest(j)), "bone %d stays at rest" % j)


func capture_or_rest(skeleton: Skeleton3D) -> Dictionary:
	# With the only modifier inactive the skeleton may not update at all; then its poses are the rests.
	var out := {}
	for i in skeleton.get_bone_count():
		out[i] = [skeleton.get_bone_global_pose(i), skeleton.get_bone_pose(i)]
	var grab := func():
		for i in skeleton.get_bone_count():
			out[i] = [skeleton.get_bone_global_pose(i), skeleton.get_bone_pose(i)]
	skeleton.skeleton_updated.connect(grab)
	await wait_frames(5)
	skeleton.skeleton_updated.disconnect(grab)
	return out


func test_hips_motion_follows_source_metre_for_metre() -> void:
	var skeleton := Rigs.rotated_humanoid_rig()
	var mocap := MocapSkeleton.new()
	mocap.hips_mode = MocapSkeleton.HIPS_ON
	setup_scene(skeleton, mocap)
	mocap.auto_map(skeleton)
	var hips := skeleton.find_bone("Hips")
	await run_then_freeze(10)
	var a: Dictionary = await capture(skeleton)
	var source_a := receiver.get_bone_global_transform(0, 0).origin
	receiver.start()
	await run_then_freeze(70)
	var b: Dictionary = await capture(skeleton)
	var source_b := receiver.get_bone_global_transform(0, 0).origin
	var rig_delta: Vector3 = b[hips][0].origin - a[hips][0].origin
	var source_delta := source_b - source_a
	check(source_delta.length() > 0.01, "the performer moved (%s)" % source_delta)
	check(rig_delta.distance_to(source_delta) < 1e-3, "hips moved %s, performer %s" % [rig_delta, source_delta])


func test_validate_reports_mapping_problems() -> void:
	var skeleton := Rigs.rotated_humanoid_rig()
	add_child(skeleton)
	var mocap := MocapSkeleton.new()
	mocap.auto_map(skeleton)
	check(mocap.validate(skeleton).is_empty(), "auto-mapped rig validates: %s" % str(mocap.validate(skeleton)))
	mocap.set_target_bone("Head", "")
	mocap.set_target_bone("Spine1", "Hips") # Hips is also the target of Hips
	mocap.set_target_bone("LeftForeArm", "NoSuchBone")
	var problems := mocap.validate(skeleton)
	var text := "\n".join(problems)
	check(text.contains("\"Head\" is not mapped"), "missing required bone reported: " + text)
	check(text.contains("used twice"), "duplicate target reported: " + text)
	check(text.contains("NoSuchBone"), "unknown target bone reported: " + text)


func test_mocap_skeleton_round_trips_as_tres() -> void:
	var skeleton := Rigs.rotated_humanoid_rig()
	add_child(skeleton)
	var mocap := MocapSkeleton.new()
	mocap.auto_map(skeleton)
	mocap.hips_mode = MocapSkeleton.HIPS_OFF
	mocap.mirror = true
	mocap.enable_left_hand = false
	mocap.calibration = PackedFloat32Array([1.0, 2.0, 3.0])
	var path := "user://mocap_skeleton_test.tres"
	check_eq(ResourceSaver.save(mocap, path), OK, "saved as .tres")
	var loaded: MocapSkeleton = ResourceLoader.load(path, "", ResourceLoader.CACHE_MODE_IGNORE)
	check(loaded != null, "loaded back")
	if loaded:
		check_eq(loaded.bone_map, mocap.bone_map, "bone_map")
		check_eq(loaded.hips_mode, MocapSkeleton.HIPS_OFF, "hips_mode")
		check_eq(loaded.mirror, true, "mirror")
		check_eq(loaded.enable_left_hand, false, "enable_left_hand")
		check_eq(loaded.calibration, PackedFloat32Array([1.0, 2.0, 3.0]), "calibration")
	DirAccess.remove_absolute(path)


func test_calibrate_makes_current_pose_the_reference() -> void:
	var skeleton := Rigs.rotated_humanoid_rig()
	var mocap := MocapSkeleton.new()
	mocap.hips_mode = MocapSkeleton.HIPS_OFF
	var modifier := setup_scene(skeleton, mocap)
	mocap.auto_map(skeleton)
	await run_then_freeze(40)
	check(not mocap.is_calibrated(), "not calibrated yet")
	check(modifier.calibrate(), "calibrate() with a frame available")
	check(mocap.is_calibrated(), "calibrated")
	# The performer's current pose is now the reference, so the frozen frame shows the rig's rest.
	var poses: Dictionary = await capture(skeleton)
	for j in skeleton.get_bone_count():
		check_rotation(poses[j][1].basis.get_rotation_quaternion(), skeleton.get_bone_rest(j).basis.get_rotation_quaternion(),
				0.05, "bone %s shows the reference pose" % skeleton.get_bone_name(j))
	mocap.clear_calibration()
	check(not mocap.is_calibrated(), "calibration cleared")


func test_calibrate_reference_pose_uses_the_posed_rig() -> void:
	var skeleton := Rigs.rotated_humanoid_rig()
	var mocap := MocapSkeleton.new()
	var modifier := setup_scene(skeleton, mocap)
	modifier.active = false
	mocap.auto_map(skeleton)
	# Pose the rig away from its rest (as if turning an A-pose into a T-pose) and take that pose as
	# the reference for the performer's T-pose.
	for b in ["LeftUpperArm", "RightUpperArm", "Spine"]:
		var j := skeleton.find_bone(b)
		skeleton.set_bone_pose_rotation(j, skeleton.get_bone_rest(j).basis.get_rotation_quaternion()
				* Quaternion(Vector3(0, 0, 1), deg_to_rad(35.0)))
	check(mocap.calibrate_reference_pose(skeleton), "calibrate_reference_pose()")
	check(mocap.is_calibrated(), "calibrated")
	var reference := {}
	for j in skeleton.get_bone_count():
		reference[j] = skeleton.get_bone_global_pose(j).basis.get_rotation_quaternion()
	skeleton.reset_bone_poses()
	modifier.active = true
	await run_then_freeze(30)
	var poses: Dictionary = await capture(skeleton)
	var names := AxisMocapReceiver.get_bone_names(AxisMocapReceiver.SKELETON_AXIS_STUDIO)
	for s in names.size():
		var target_name := mocap.get_target_bone(names[s])
		if target_name == "":
			continue
		var j := skeleton.find_bone(target_name)
		var expected: Quaternion = receiver.get_bone_global_transform(0, s).basis.get_rotation_quaternion() * reference[j]
		check_rotation(poses[j][0].basis.get_rotation_quaternion(), expected, 0.05, "%s against the posed reference" % target_name)


func test_bone_map_snapshots_survive_later_edits() -> void:
	# Undo keeps the Dictionary get_bone_map() returned; later edits must not change it.
	var skeleton := Rigs.rotated_humanoid_rig()
	add_child(skeleton)
	var mocap := MocapSkeleton.new()
	mocap.auto_map(skeleton)
	var snapshot: Dictionary = mocap.bone_map
	var count := snapshot.size()
	check(count >= 18, "auto-mapped (%d)" % count)
	mocap.set_target_bone("Head", "")
	check_eq(mocap.get_target_bone("Head"), "", "Head unmapped")
	mocap.clear_mapping()
	check(mocap.bone_map.is_empty(), "cleared")
	check_eq(snapshot.size(), count, "the snapshot kept every entry")
	check_eq(snapshot.get("Head", ""), "Head", "the snapshot still maps Head")
	mocap.bone_map = snapshot
	check_eq(mocap.get_target_bone("Head"), "Head", "restored from the snapshot")


## Metres between the rig's Hips and the receiver's newest frame, one second into the stream.
func hips_lag_while_live(skeleton: Skeleton3D) -> float:
	await wait_until(func(): return receiver.get_avatars().size() > 0)
	await wait_until(func(): return receiver.get_avatars()[0]["last_frame_index"] >= 60)
	var live: Dictionary = await capture(skeleton)
	return (live[0][0] as Transform3D).origin.distance_to(receiver.get_bone_global_transform(0, 0).origin)


func test_interpolation_delay_lags_then_settles_on_the_newest_frame() -> void:
	var skeleton := Rigs.axis_rig()
	var mocap := MocapSkeleton.new()
	mocap.hips_mode = MocapSkeleton.HIPS_ON
	mocap.interpolation_delay = 0.25
	var modifier := setup_scene(skeleton, mocap)
	mocap.auto_map(skeleton)
	var lag: float = await hips_lag_while_live(skeleton)
	check(modifier.has_pose(), "the delayed modifier has a pose")
	check(lag > 0.02, "while live, the Hips are %.3f m behind the newest frame" % lag)
	# Once the stream stops, the buffer runs out of newer frames and holds the newest one.
	receiver.stop()
	await get_tree().create_timer(0.6).timeout
	var settled: Dictionary = await capture(skeleton)
	var last := receiver.get_bone_global_transform(0, 0).origin
	var gap: float = (settled[0][0] as Transform3D).origin.distance_to(last)
	check(gap < 1e-3, "after the delay the Hips reach the newest frame (%.5f m away)" % gap)


func test_one_euro_filter_smooths_the_live_pose() -> void:
	var skeleton := Rigs.axis_rig()
	var mocap := MocapSkeleton.new()
	mocap.hips_mode = MocapSkeleton.HIPS_ON
	mocap.filter_enabled = true
	mocap.filter_min_cutoff = 0.1 # Hz: heavy smoothing, so the lag is plain to see
	mocap.filter_beta = 0.0
	var modifier := setup_scene(skeleton, mocap)
	mocap.auto_map(skeleton)
	var lag: float = await hips_lag_while_live(skeleton)
	check(modifier.has_pose(), "the filtered modifier has a pose")
	check(lag > 0.02, "the filtered Hips trail the newest frame by %.3f m" % lag)
