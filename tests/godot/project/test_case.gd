# Base class of every tests/godot/tests/test_*.gd (see ../README.md).
#
#   extends "res://test_case.gd"
#   func test_something() -> void:      # may await; one fresh instance per test method
#       check(1 + 1 == 2, "arithmetic")
#
# The instance is a Node added under the SceneTree root before the test runs and freed after it,
# so nodes added with add_child() are cleaned up with it.
extends Node

var failures := PackedStringArray()
var skipped_reason := ""
var _saved_max_fps := -1


func _notification(what: int) -> void:
	if what == NOTIFICATION_EXIT_TREE and _saved_max_fps >= 0:
		Engine.max_fps = _saved_max_fps
		_saved_max_fps = -1


## Caps the main loop at `fps` (Engine.max_fps), e.g. slower than a stream; the test's end
## restores the previous cap.
func set_main_loop_fps(fps: int) -> void:
	if _saved_max_fps < 0:
		_saved_max_fps = Engine.max_fps
	Engine.max_fps = fps


## The built command-line tool (bin/axis-mocap of the repository); when it is not built, "" and
## the running test is marked skipped (it returns at once).
## The CLI the tests drive (`scons cli`; under a Windows Godot, the mingw-w64 build of
## `scons core_platform=windows cli`, which a Windows process can start and kill).
func cli() -> String:
	var repo := ProjectSettings.globalize_path("res://").path_join("../../..").simplify_path()
	if OS.get_name() == "Windows":
		return repo.path_join("build/windows-x86_64/cli/axis-mocap.exe")
	return repo.path_join("bin/axis-mocap")


func require_cli() -> String:
	var path := cli()
	if FileAccess.file_exists(path):
		return path
	skip("%s is not built" % path)
	return ""


func check(condition: bool, message: String) -> bool:
	if not condition:
		failures.append(message)
	return condition


func check_eq(actual, expected, message: String) -> bool:
	# GDScript's == raises an error for mismatched types; a type mismatch is a plain failure here.
	var numbers := [TYPE_INT, TYPE_FLOAT]
	var same_kind := typeof(actual) == typeof(expected) or (typeof(actual) in numbers and typeof(expected) in numbers)
	return check(same_kind and actual == expected, "%s: expected %s, got %s" % [message, str(expected), str(actual)])


func check_near(actual: float, expected: float, tolerance: float, message: String) -> bool:
	return check(absf(actual - expected) <= tolerance,
			"%s: expected %f ± %f, got %f" % [message, expected, tolerance, actual])


## Angle in degrees between two rotations (q and -q are the same rotation). Computed in double
## precision from the components (GDScript floats): Quaternion.dot() is single precision, and acos
## of a dot near 1 cannot tell angles below about 0.04 degrees apart (one float step of the dot is
## 0.0396 degrees, two are 0.056), which is the size of the budgets measured with it.
func angle_deg(a: Quaternion, b: Quaternion) -> float:
	var la := sqrt(float(a.x) * a.x + float(a.y) * a.y + float(a.z) * a.z + float(a.w) * a.w)
	var lb := sqrt(float(b.x) * b.x + float(b.y) * b.y + float(b.z) * b.z + float(b.w) * b.w)
	if la < 1e-12 or lb < 1e-12:
		return 180.0
	var ax := a.x / la
	var ay := a.y / la
	var az := a.z / la
	var aw := a.w / la
	var bx := b.x / lb
	var by := b.y / lb
	var bz := b.z / lb
	var bw := b.w / lb
	# The relative rotation conj(a) * b: its vector part is sin(angle / 2), its w cos(angle / 2).
	var w := aw * bw + ax * bx + ay * by + az * bz
	var x := aw * bx - ax * bw - ay * bz + az * by
	var y := aw * by + ax * bz - ay * bw - az * bx
	var z := aw * bz - ax * by + ay * bx - az * bw
	return rad_to_deg(2.0 * atan2(sqrt(x * x + y * y + z * z), absf(w)))


func check_rotation(actual: Quaternion, expected: Quaternion, tolerance_deg: float, message: String) -> bool:
	var angle := angle_deg(actual, expected)
	return check(angle <= tolerance_deg, "%s: rotations differ by %.4f° (> %.4f°): got %s, expected %s"
			% [message, angle, tolerance_deg, str(actual), str(expected)])


## Marks the running test as skipped (neither passed nor failed) and says why.
func skip(reason: String) -> void:
	skipped_reason = reason


## True in an editor build of Godot; else the test reports a skip (an export template, e.g. a
## Windows template under Wine, cannot open the editor).
func require_editor_build() -> bool:
	if OS.has_feature("editor"):
		return true
	skip("needs an editor build of Godot (this one is an export template)")
	return false


func wait_frames(count: int) -> void:
	for i in count:
		await get_tree().process_frame


## Waits until `condition` returns true or `timeout_s` passes; returns the last value. This is a
## bounded wait, not a timing assertion: the caller checks the condition itself.
func wait_until(condition: Callable, timeout_s: float = 5.0) -> bool:
	var deadline := Time.get_ticks_msec() + int(timeout_s * 1000.0)
	while not condition.call():
		if Time.get_ticks_msec() > deadline:
			return false
		await get_tree().process_frame
	return true


## Stops `recorder`'s take and waits until it is finalised (the worker builds the Animation and
## writes the library file); returns the Animation recording_stopped handed over, or null.
func stop_take(recorder: AxisMocapRecorder, timeout_s: float = 30.0) -> Animation:
	var got: Array[Animation] = []
	var on_stopped := func(_take: String, animation: Animation) -> void: got.append(animation)
	recorder.recording_stopped.connect(on_stopped)
	var stopped := recorder.stop()
	if stopped:
		await wait_until(func() -> bool: return recorder.get_finalizing_takes().is_empty(), timeout_s)
	recorder.recording_stopped.disconnect(on_stopped)
	return got[0] if not got.is_empty() else null


## Collects the arguments of every emission of `sig` into the returned array.
func record_signal(sig: Signal) -> Array:
	var calls: Array = []
	var collect := func(a = null, b = null, c = null):
		var args := []
		for v in [a, b, c]:
			if v != null:
				args.append(v)
		calls.append(args)
	sig.connect(collect)
	return calls


## Bone poses after all modifiers ran, {bone: [global pose, local pose]}: Skeleton3D restores the
## unmodified poses once it has drawn, so they are only readable inside skeleton_updated.
func capture(skeleton: Skeleton3D) -> Dictionary:
	var out := {}
	var grab := func():
		if out.is_empty():
			for i in skeleton.get_bone_count():
				out[i] = [skeleton.get_bone_global_pose(i), skeleton.get_bone_pose(i)]
	skeleton.skeleton_updated.connect(grab)
	await wait_until(func(): return not out.is_empty(), 3.0)
	await wait_frames(2) # a second update, in case the first one ran before the freeze
	out.clear()
	await wait_until(func(): return not out.is_empty(), 3.0)
	skeleton.skeleton_updated.disconnect(grab)
	return out


## An AxisMocapModifier3D with `mocap` under `skeleton`, following `receiver`.
## A recorder under this node of a modifier that drives `skeleton` from `receiver` (auto-mapped,
## Hips on): the recording tests' scene. `player` may be null; `library_path` "" keeps takes in memory.
func add_recorded_rig(
	skeleton: Skeleton3D, receiver: AxisMocapReceiver, player: AnimationPlayer, library_path: String
) -> AxisMocapRecorder:
	var mocap := MocapSkeleton.new()
	mocap.hips_mode = MocapSkeleton.HIPS_ON
	mocap.auto_map(skeleton)
	var modifier := add_modifier(skeleton, receiver, mocap)
	var recorder := AxisMocapRecorder.new()
	add_child(recorder)
	recorder.modifier = recorder.get_path_to(modifier)
	if player != null:
		recorder.animation_player = recorder.get_path_to(player)
	recorder.library_path = library_path
	return recorder


func add_modifier(skeleton: Skeleton3D, receiver: AxisMocapReceiver, mocap: MocapSkeleton) -> AxisMocapModifier3D:
	var modifier := AxisMocapModifier3D.new()
	modifier.mocap_skeleton = mocap
	skeleton.add_child(modifier)
	modifier.receiver = modifier.get_path_to(receiver)
	return modifier
