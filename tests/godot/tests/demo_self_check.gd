# test_demo_project.gd's harness, not a test of its own: the main loop of a demo_project run
# (godot --path demo_project -s <this file> -- --port=N). It opens the demo's main scene as the
# game would, waits until every performer is posed (or SELF_CHECK_TIMEOUT_MSEC), takes five
# snapshots 0.2 s apart, prints one "AXIS_DEMO_CHECK {json}" line with what happened and quits.
# It knows the demo only by the names of its nodes and properties, so the demo carries no test code.
extends SceneTree

const SELF_CHECK_TIMEOUT_MSEC := 15000

var _main: Node
var _samples: Array[Dictionary] = []
var _next_msec := 0
var _start_msec := 0


func _initialize() -> void:
	change_scene_to_file(ProjectSettings.get_setting("application/run/main_scene"))
	_start_msec = Time.get_ticks_msec()


func _process(_delta: float) -> bool:
	_main = current_scene
	if _main == null or not _main.is_node_ready():
		return false
	var now := Time.get_ticks_msec()
	var receiver: AxisMocapReceiver = _main.receiver
	var posed := receiver.get_avatars().size() >= int(_main.simulator_avatars)
	for rig in _main.performers:
		posed = posed and rig.modifier != null and rig.modifier.has_pose()
	var timed_out := now - _start_msec > SELF_CHECK_TIMEOUT_MSEC
	if not timed_out and (not posed or now < _next_msec):
		return false
	_samples.append(_snapshot())
	_next_msec = now + 200
	if _samples.size() < 5 and not timed_out:
		return false
	print("AXIS_DEMO_CHECK " + JSON.stringify(_report(timed_out)))
	quit(0)
	return false


## What the demo shows and did, from the first and the last snapshot.
func _report(timed_out: bool) -> Dictionary:
	var receiver: AxisMocapReceiver = _main.receiver
	var first: Dictionary = _samples[0]
	var last: Dictionary = _samples[-1]
	var rigs := {}
	for name: String in last.rigs:
		var a: Dictionary = first.rigs[name]
		var b: Dictionary = last.rigs[name]
		# How far the left thigh swung away from its first direction: the walk swings it.
		var moved := 0.0
		var lowest_toe := INF
		for sample in _samples:
			lowest_toe = minf(lowest_toe, float(sample.rigs[name].toe_height))
			moved = maxf(moved, rad_to_deg((a.thigh as Vector3).angle_to(sample.rigs[name].thigh as Vector3)))
		var rig: Node = _main.get_node(NodePath(name))
		var mocap: MocapSkeleton = rig.mocap_skeleton
		rigs[name] = {
			# Saved with main.tscn, not generated: owned by the scene root, mapping from a .tres.
			"modifier_saved": rig.modifier != null and rig.modifier.owner == _main,
			"skeleton_saved":
			rig.skeleton != null and rig.skeleton.owner == rig and rig.scene_file_path.ends_with(".tscn"),
			"mapping_path": mocap.resource_path if mocap != null else "",
			"mapped_bones": mocap.bone_map.size() if mocap != null else 0,
			"avatar": b.avatar,
			"has_pose": b.has_pose,
			"moved_deg": moved,
			"hips_height": b.hips_height,
			"lowest_toe": lowest_toe,
		}
	# The A-pose rig follows the selected avatar (0) like Performer0: their upper arms must point
	# the same way if retargeting handles the different rest pose and bone axes.
	var arm_a: Vector3 = last.rigs["ARig"].upper_arm
	var arm_p: Vector3 = last.rigs["Performer0"].upper_arm
	var names := []
	for a: Dictionary in receiver.get_avatars():
		names.append(String(a.name))
	return {
		"timed_out": timed_out,
		"fell_back": _main.fell_back,
		"simulate": receiver.simulate,
		"running": receiver.is_running(),
		"avatars": names,
		"note_visible": _main.note_label.visible,
		"note": _main.note_label.text,
		"hud": _main.status_label.text,
		"rigs": rigs,
		"a_rig_arm_vs_performer0_deg": rad_to_deg(arm_a.angle_to(arm_p)),
		"timecode": _main.timecode_label.text,
		"trail_points": _main.trail.size(),
		"calc_lost_parts": _lost_parts(receiver.get_calc_frame(_main.selected_avatar)),
		"xr_tracker_live": _xr_tracker_live(),
	}


## Whether the XR mannequin's body tracker is published and carries data (the XR path of the demo).
func _xr_tracker_live() -> bool:
	var xr := _main.get_node_or_null(^"XrMannequin")
	if xr == null:
		return false
	var tracker := XRServer.get_tracker(StringName(xr.get(&"tracker_name"))) as XRBodyTracker
	return tracker != null and tracker.has_tracking_data


## How many body parts of a Calc frame are flagged lost (-1 without a frame).
static func _lost_parts(frame: Dictionary) -> int:
	if frame.is_empty():
		return -1
	var lost := 0
	for flag in frame["lost"]:
		lost += int(flag)
	return lost


func _snapshot() -> Dictionary:
	var rigs := {}
	var all: Array = _main.performers.duplicate()
	all.append(_main.a_rig)
	for rig in all:
		# Skeleton3D restores its unmodified poses after each update, so read where the bone
		# attachments (which follow the final, modified pose) were put.
		var sk: Skeleton3D = rig.skeleton
		var pos := func(bone: String) -> Vector3: return (sk.get_node("%s_attachment" % bone) as Node3D).transform.origin
		rigs[String(rig.name)] = {
			"avatar": rig.avatar_index,
			"has_pose": rig.modifier != null and rig.modifier.has_pose(),
			"thigh": pos.call("LeftLowerLeg") - pos.call("LeftUpperLeg"),
			"upper_arm": pos.call("LeftLowerArm") - pos.call("LeftUpperArm"),
			"hips_height": (pos.call("Hips") as Vector3).y,
			# Where the toe capsules' bones start (the ball of the foot), relative to the floor.
			"toe_height": minf((pos.call("LeftToes") as Vector3).y, (pos.call("RightToes") as Vector3).y),
		}
	return {"rigs": rigs}
