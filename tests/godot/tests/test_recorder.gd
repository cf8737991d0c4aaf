# AxisMocapRecorder: takes from the modifier's output into an AnimationLibrary, saved atomically.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")

var receiver: AxisMocapReceiver
var skeleton: Skeleton3D
var modifier: AxisMocapModifier3D
var player: AnimationPlayer
var recorder: AxisMocapRecorder


func setup_scene(library_path: String) -> void:
	receiver = AxisMocapReceiver.new()
	receiver.simulate = true
	add_child(receiver)
	var rig := Node3D.new() # the AnimationPlayer's root (its default root_node is "..")
	rig.name = "Rig"
	add_child(rig)
	skeleton = Rigs.rotated_humanoid_rig()
	rig.add_child(skeleton)
	player = AnimationPlayer.new()
	player.name = "AnimationPlayer"
	rig.add_child(player)
	recorder = add_recorded_rig(skeleton, receiver, player, library_path)
	modifier = recorder.get_node(recorder.modifier) as AxisMocapModifier3D
	recorder.library_name = "mocap"
	await wait_until(func(): return modifier.has_pose())


func remove_file(path: String) -> void:
	if FileAccess.file_exists(path):
		DirAccess.remove_absolute(path)


## Records while sampling what the modifier wrote (bone local poses at pose_applied, before the
## skeleton blends by influence). The recorder keeps every stream frame on its own (not render
## frames), so each sampled pose is one of the take's frames.
func record_take(take: String, frames: int) -> Array:
	var samples := []
	check(recorder.start(take), "start()")
	check(recorder.is_recording(), "is_recording()")
	var bones := ["Hips", "LeftUpperArm", "RightLowerLeg", "Head"]
	var sample := func():
		if recorder.get_recorded_frames() == 0:
			return
		var row := {}
		for b in bones:
			var j := skeleton.find_bone(b)
			row[b] = [skeleton.get_bone_pose_rotation(j), skeleton.get_bone_pose_position(j)]
		samples.append(row)
	modifier.pose_applied.connect(sample)
	await wait_until(func(): return recorder.get_recorded_frames() >= frames, 10.0)
	modifier.pose_applied.disconnect(sample)
	return samples


func find_track(animation: Animation, path: String, track_type: int) -> int:
	for i in animation.get_track_count():
		if String(animation.track_get_path(i)) == path and animation.track_get_type(i) == track_type:
			return i
	return -1


## The take time whose Hips pose is nearest `row`'s (a coarse scan, then a fine one around it).
func best_time(animation: Animation, rt: int, pt: int, row: Dictionary) -> float:
	var cost := func(t: float) -> float:
		var q: Quaternion = animation.rotation_track_interpolate(rt, t)
		var p: Vector3 = animation.position_track_interpolate(pt, t)
		return angle_deg(q, row["Hips"][0]) + p.distance_to(row["Hips"][1]) * 1000.0
	var best := 0.0
	var best_cost := INF
	var t := 0.0
	while t <= animation.length:
		var c: float = cost.call(t)
		if c < best_cost:
			best_cost = c
			best = t
		t += 0.001
	var fine := maxf(0.0, best - 0.001)
	while fine <= minf(animation.length, best + 0.001):
		var c: float = cost.call(fine)
		if c < best_cost:
			best_cost = c
			best = fine
		fine += 0.00002
	return best


func check_clip_matches(animation: Animation, samples: Array) -> void:
	check(samples.size() >= 20, "sampled %d frames" % samples.size())
	var hips_rt := find_track(animation, "Skeleton3D:Hips", Animation.TYPE_ROTATION_3D)
	var pt := find_track(animation, "Skeleton3D:Hips", Animation.TYPE_POSITION_3D)
	if not check(hips_rt >= 0 and pt >= 0, "Hips rotation and position tracks"):
		return
	check(find_track(animation, "Skeleton3D:Head", Animation.TYPE_POSITION_3D) < 0, "no position track for Head")
	# Every pose the modifier showed is in the take, at one time, for every bone at once.
	for row in samples:
		var t := best_time(animation, hips_rt, pt, row)
		var p: Vector3 = animation.position_track_interpolate(pt, t)
		check(p.distance_to(row["Hips"][1]) < 0.001, "Hips position at %.4f s: %s vs %s" % [t, p, row["Hips"][1]])
		for b in ["Hips", "LeftUpperArm", "RightLowerLeg", "Head"]:
			var path: String = "Skeleton3D:" + b
			var rt := find_track(animation, path, Animation.TYPE_ROTATION_3D)
			if not check(rt >= 0, "rotation track " + path):
				continue
			var q: Quaternion = animation.rotation_track_interpolate(rt, t)
			# Key reduction keeps the played-back curve within its 0.1° tolerance.
			check_rotation(q, row[b][0], 0.15, "%s rotation at %.4f s" % [path, t])


func test_recorded_clip_matches_stream_and_is_saved() -> void:
	var path := "user://test_takes.res"
	remove_file(path)
	await setup_scene(path)
	var started := record_signal(recorder.recording_started)
	var stopped := record_signal(recorder.recording_stopped)
	var saved := record_signal(recorder.take_saved)
	var samples: Array = await record_take("walk", 40)
	var animation := await stop_take(recorder)
	check(not recorder.is_recording(), "stopped")
	check(animation != null, "recording_stopped hands over the Animation")
	check_eq(started.size(), 1, "recording_started")
	check_eq(stopped.size(), 1, "recording_stopped")
	check_eq(saved, [[path]], "take_saved with the library path")
	if animation == null:
		return
	check_near(animation.length, recorder.get_recorded_length(), 1e-4, "length covers the take")
	check_clip_matches(animation, samples)
	check(player.has_animation("mocap/walk"), "the player got the take in library 'mocap'")
	# Track paths resolve from the player's root node.
	var root := player.get_node(player.root_node)
	check(root.get_node_or_null(NodePath("Skeleton3D")) == skeleton, "track paths are relative to the player's root")
	check(FileAccess.file_exists(path), "library file written")
	var loaded: AnimationLibrary = ResourceLoader.load(path, "", ResourceLoader.CACHE_MODE_IGNORE)
	check(loaded != null and loaded.has_animation("walk"), "the saved library holds the take")
	if loaded and loaded.has_animation("walk"):
		check_clip_matches(loaded.get_animation("walk"), samples)
	# A second take with the same name does not replace the first.
	await record_take("walk", 5)
	await stop_take(recorder)
	loaded = ResourceLoader.load(path, "", ResourceLoader.CACHE_MODE_IGNORE)
	check(loaded.has_animation("walk") and loaded.has_animation("walk_2"), "second take saved as walk_2")
	remove_file(path)


func test_tres_library() -> void:
	var path := "user://test_takes.tres"
	remove_file(path)
	await setup_scene(path)
	var samples: Array = await record_take("tres_take", 20)
	await stop_take(recorder)
	var text := FileAccess.get_file_as_string(path)
	check(text.begins_with("[gd_resource type=\"AnimationLibrary\""), "text resource written")
	var loaded: AnimationLibrary = ResourceLoader.load(path, "", ResourceLoader.CACHE_MODE_IGNORE)
	check(loaded != null and loaded.has_animation("tres_take"), "loads back")
	if loaded and loaded.has_animation("tres_take"):
		check_clip_matches(loaded.get_animation("tres_take"), samples)
	remove_file(path)


func test_failed_save_keeps_existing_library() -> void:
	var path := "user://test_keep.res"
	remove_file(path)
	var existing := AnimationLibrary.new()
	var old := Animation.new()
	old.length = 1.5
	existing.add_animation("old", old)
	check_eq(ResourceSaver.save(existing, path), OK, "existing library saved")
	var before := FileAccess.get_file_as_bytes(path)
	await setup_scene(path)
	# The recorder writes ".test_keep.saving.res" first; a directory in its place makes that fail.
	var temp := "user://.test_keep.saving.res"
	DirAccess.make_dir_absolute(temp)
	var saved := record_signal(recorder.take_saved)
	var failed := record_signal(recorder.take_save_failed)
	await record_take("lost", 5)
	var animation := await stop_take(recorder)
	check(animation != null, "the take is still handed over")
	check(saved.is_empty(), "take_saved not emitted")
	check_eq(failed.size(), 1, "take_save_failed emitted once")
	if failed.size() == 1:
		check_eq(failed[0][0], path, "take_save_failed with the library path")
		check(String(failed[0][1]).contains("unchanged"), "and the reason: %s" % failed[0][1])
	check_eq(FileAccess.get_file_as_bytes(path), before, "existing library file untouched")
	var loaded: AnimationLibrary = ResourceLoader.load(path, "", ResourceLoader.CACHE_MODE_IGNORE)
	check(loaded != null and loaded.has_animation("old"), "existing library still loads")
	DirAccess.remove_absolute(temp)
	remove_file(path)


func test_recorder_without_modifier_refuses_to_start() -> void:
	var r := AxisMocapRecorder.new()
	add_child(r)
	check(not r.start("x"), "start() without a modifier fails")
	check(not r.is_recording(), "not recording")
