# The receiver owns the performer: one skeleton kind for every consumer, and one decode (FK) per
# stream frame per avatar however many modifiers follow it. Axis Neuron streams map, validate and
# drive with Axis Neuron names.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")
const MappingModel := preload("res://addons/axis_mocap/editor/mapping_model.gd")
const NEURON := AxisMocapReceiver.SKELETON_AXIS_NEURON
const STUDIO := AxisMocapReceiver.SKELETON_AXIS_STUDIO


func test_axis_neuron_stream_maps_validates_and_drives() -> void:
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	receiver.skeleton_kind = NEURON
	add_child(receiver)
	var skeleton := Rigs.axis_rig(NEURON)
	add_child(skeleton)
	var mocap := MocapSkeleton.new()
	mocap.hips_mode = MocapSkeleton.HIPS_ON
	var modifier := add_modifier(skeleton, receiver, mocap)
	# The mapping UI lists the receiver's kind: Spine3, no Neck1.
	var kind := MappingModel.stream_kind(mocap, self)
	check_eq(kind, NEURON, "the stream kind comes from the receiver")
	var body: PackedStringArray = MappingModel.axis_bone_groups(kind)[0][1]
	check(body.has("Spine3") and not body.has("Neck1"), "Axis Neuron body rows: %s" % str(body))
	var studio_body: PackedStringArray = MappingModel.axis_bone_groups(STUDIO)[0][1]
	check(studio_body.has("Neck1") and not studio_body.has("Spine3"), "Axis Studio body rows")
	mocap.source_skeleton = kind # what the mapping editor does before auto-mapping
	var mapped: Dictionary = mocap.auto_map(skeleton)
	check_eq(mapped["mapped"], 59, "every Axis Neuron bone maps")
	check(mocap.get_bone_map().has("Spine3"), "Spine3 is mapped")
	var problems := mocap.validate(skeleton, NEURON)
	check(problems.is_empty(), "no problems for the Neuron stream: %s" % str(problems))
	var for_studio := mocap.validate(skeleton, STUDIO)
	check(not for_studio.is_empty() and "made for the Axis Neuron" in for_studio[0],
			"a Neuron map checked against a Studio stream warns first: %s" % str(for_studio))
	# Drive: the rig reproduces the receiver's pose, Spine3 included.
	await wait_until(func(): return receiver.get_avatars().size() > 0 and receiver.get_avatars()[0]["last_frame_index"] >= 20)
	receiver.stop()
	var poses: Dictionary = await capture(skeleton)
	check(modifier.has_pose(), "modifier has a pose")
	check_eq(poses.size(), 59, "every bone")
	for i in poses.size():
		var expected := receiver.get_bone_global_transform(0, i)
		var actual: Transform3D = poses[i][0]
		if not check_rotation(actual.basis.get_rotation_quaternion(), expected.basis.get_rotation_quaternion(), 0.05,
				"bone %s" % skeleton.get_bone_name(i)):
			break


func test_studio_map_on_neuron_stream_still_drives_and_says_why() -> void:
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	receiver.skeleton_kind = NEURON
	add_child(receiver)
	var skeleton := Rigs.axis_rig() # Axis Studio names
	add_child(skeleton)
	var mocap := MocapSkeleton.new() # an old resource: made for Axis Studio
	mocap.auto_map(skeleton)
	var problems := mocap.validate(skeleton, receiver.skeleton_kind)
	check(not problems.is_empty() and "made for the Axis Studio" in problems[0], "mismatch warned: %s" % str(problems))
	check(problems.size() >= 2 and "\"Neck1\" is not a bone" in " ".join(problems), "Neck1 is not a Neuron bone")
	var modifier := add_modifier(skeleton, receiver, mocap)
	check(await wait_until(func(): return modifier.has_pose(), 5.0), "the common bones are still driven")


func test_four_modifiers_share_one_decode_per_stream_frame() -> void:
	for consumers in [1, 4]:
		var receiver := AxisMocapReceiver.new()
		receiver.simulate = true
		receiver.simulator_rate = 120
		add_child(receiver)
		var modifiers := []
		for c in consumers:
			var skeleton := Rigs.axis_rig()
			add_child(skeleton)
			var mocap := MocapSkeleton.new()
			mocap.auto_map(skeleton)
			modifiers.append(add_modifier(skeleton, receiver, mocap))
		await wait_until(func(): return modifiers.all(func(m): return m.has_pose()), 5.0)
		var frames_before: int = receiver.get_avatars()[0]["frames"]
		var decodes_before: int = receiver.get_stats()["pose_decodes"]
		await wait_frames(60)
		var frames: int = receiver.get_avatars()[0]["frames"] - frames_before
		var decodes: int = receiver.get_stats()["pose_decodes"] - decodes_before
		print("  %d modifier(s) on one avatar: %d stream frames, %d decodes (%.2f per frame)" %
				[consumers, frames, decodes, float(decodes) / max(1, frames)])
		check(frames > 10, "the stream runs (%d frames)" % frames)
		# At most one decode per stream frame, whatever the number of modifiers (fewer when a
		# render frame skipped over frames: the live path only decodes the newest).
		check(decodes <= frames + 1, "%d modifiers: %d decodes for %d frames" % [consumers, decodes, frames])
		check(decodes > 0, "decoded")
		receiver.queue_free()
		for m in modifiers:
			m.get_parent().queue_free()
		await wait_frames(2)


# The skeleton is part of the session's configuration: changing it restarts the session, and the
# frames after are posed on the receive thread with the new skeleton (its bone hierarchy here).
func test_skeleton_kind_change_restarts_the_session_posed_with_the_new_skeleton() -> void:
	var studio_parents := AxisMocapReceiver.get_bone_parents(STUDIO)
	var neuron_parents := AxisMocapReceiver.get_bone_parents(NEURON)
	check(studio_parents != neuron_parents, "the two kinds differ in their hierarchy")
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	add_child(receiver)
	check(await wait_until(func(): return receiver.get_stats()["pose_decodes"] > 30), "the first session poses")
	var stops := record_signal(receiver.disconnected)
	var decodes_before: int = receiver.get_stats()["pose_decodes"]
	receiver.skeleton_kind = NEURON
	check(receiver.is_running(), "running again at once")
	check_eq(stops.size(), 1, "the session was stopped")
	check(receiver.get_stats()["pose_decodes"] < decodes_before, "a new session counts from 0")
	check(await wait_until(func(): return receiver.get_stats()["pose_decodes"] > 10), "the new session poses")
	receiver.stop() # the newest pose stays readable, and holds still for the comparison
	check(follows_hierarchy(receiver, neuron_parents), "posed with the Axis Neuron hierarchy")
	check(not follows_hierarchy(receiver, studio_parents), "not with the Axis Studio one")


# Each bone's global transform is its parent's times its local one, by `parents`.
func follows_hierarchy(receiver: AxisMocapReceiver, parents: PackedInt32Array) -> bool:
	for i in parents.size():
		if parents[i] < 0:
			continue
		var expected := receiver.get_bone_global_transform(0, parents[i]) * receiver.get_bone_transform(0, i)
		var actual := receiver.get_bone_global_transform(0, i)
		if actual.origin.distance_to(expected.origin) > 1e-4:
			return false
	return true
