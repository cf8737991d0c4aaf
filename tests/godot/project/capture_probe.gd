# Plays a capture through an AxisMocapReceiver (simulator_file, no loop) until it has played out,
# then writes what the receiver saw as JSON, for tests/e2e/test_replay_paths.py, which compares it
# with what `axis-mocap decode` reads from the same file:
#   godot --headless --path tests/godot/project -s res://capture_probe.gd -- CAPTURE OUT.json
# Output: the disconnected reason, the session's frame and pose counts, and per avatar its BVH
# frame count, the last frame index and the last frame's Hips position in metres.
extends SceneTree

const TIMEOUT_MS := 30000

var receiver: AxisMocapReceiver
var reason := ""


func _initialize() -> void:
	var args := OS.get_cmdline_user_args()
	if args.size() != 2:
		printerr("capture_probe: CAPTURE OUT.json")
		quit(2)
		return
	receiver = AxisMocapReceiver.new()
	receiver.autostart = false
	receiver.simulate = true
	receiver.simulator_file = args[0]
	receiver.simulator_loop = false
	receiver.disconnected.connect(func(why: String) -> void: reason = why)
	root.add_child(receiver)
	_play(args[1])


func _play(out_path: String) -> void:
	if not receiver.start():
		printerr("capture_probe: the receiver did not start")
		quit(1)
		return
	var started := Time.get_ticks_msec()
	while reason.is_empty() and Time.get_ticks_msec() - started < TIMEOUT_MS:
		await process_frame
	var avatars: Array[Dictionary] = []
	for a: Dictionary in receiver.get_avatars():
		var index := int(a["index"])
		var hips: Vector3 = receiver.get_bone_transform(index, 0).origin
		(
			avatars
			. append(
				{
					"index": index,
					"bvh_frames": int(a["frames"]),
					"last_frame_index": int(a["last_frame_index"]),
					"hips_m": [hips.x, hips.y, hips.z],
				}
			)
		)
	var stats: Dictionary = receiver.get_stats()
	var out := {
		"reason": reason,
		"frames": int(stats["frames"]),
		"pose_decodes": int(stats["pose_decodes"]),
		"avatars": avatars,
	}
	receiver.stop()
	var file := FileAccess.open(out_path, FileAccess.WRITE)
	if file == null:
		printerr("capture_probe: cannot write %s" % out_path)
		quit(1)
		return
	file.store_string(JSON.stringify(out))
	file.close()
	quit(0 if not reason.is_empty() else 1)
