# A take recorded through the dock's code path (TakeSession: the temporary AxisMocapRecorder the
# Axis Mocap panel creates on Record and removes on Stop): it lands in the AnimationPlayer's
# library at once, is saved to the library file, reloads from disk, and plays back with the
# stream off, posing the rig as its keys say.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")

const TakeSession := preload("res://addons/axis_mocap/editor/take_session.gd")
const MappingActions := preload("res://addons/axis_mocap/editor/mapping_actions.gd")

var library_path := ""


## Scene: receiver (simulator), Rig/Skeleton3D/AxisMocapModifier3D, AnimationPlayer (root: this node).
func _scene() -> Dictionary:
	var receiver := AxisMocapReceiver.new()
	receiver.name = "Receiver"
	receiver.autostart = false
	receiver.simulate = true
	add_child(receiver)
	var rig := Node3D.new()
	rig.name = "Rig"
	add_child(rig)
	var skeleton := Rigs.profile_rig()
	rig.add_child(skeleton)
	var mocap := MocapSkeleton.new()
	var undo := UndoRedo.new()
	MappingActions.new(undo).apply_auto_map(mocap, skeleton, 0)
	undo.free()
	var modifier := AxisMocapModifier3D.new()
	modifier.name = "AxisMocapModifier3D"
	skeleton.add_child(modifier)
	modifier.receiver = modifier.get_path_to(receiver)
	modifier.mocap_skeleton = mocap
	var player := AnimationPlayer.new()
	player.name = "AnimationPlayer"
	add_child(player)
	library_path = "user://test_editor_takes_%d.res" % Time.get_ticks_usec()
	return {"receiver": receiver, "skeleton": skeleton, "modifier": modifier, "player": player}


func _exit_tree() -> void:
	if not library_path.is_empty():
		DirAccess.remove_absolute(ProjectSettings.globalize_path(library_path))


func test_record_save_reload_play() -> void:
	var s := _scene()
	var receiver: AxisMocapReceiver = s.receiver
	var skeleton: Skeleton3D = s.skeleton
	var modifier: AxisMocapModifier3D = s.modifier
	var player: AnimationPlayer = s.player
	receiver.start()
	check(await wait_until(func() -> bool: return modifier.has_pose(), 5.0), "the modifier poses the rig from the simulator")

	var session := TakeSession.new()
	var finished := []
	session.take_finished.connect(func(n: String, a: Animation, p: String) -> void: finished.append([n, a, p]))
	check(session.start(self, modifier, player, "", library_path), "Record starts: " + session.last_error)
	check_eq(session.take_name, "take_001", "an empty take name becomes take_001")
	check(session.is_recording(), "recording")
	check_eq(get_node_or_null("AxisMocapTakeRecorder") != null, true, "the temporary recorder sits under the host")
	check(await wait_until(func() -> bool: return session.recorded_frames() >= 40, 5.0), "40 frames recorded")
	var usec := Time.get_ticks_usec()
	check(session.stop(), "Stop ends the take: " + session.last_error)
	var stop_ms := (Time.get_ticks_usec() - usec) / 1000.0
	check(not session.is_recording(), "stopped")
	check(session.is_finishing(), "the take is being written")
	check(session.finishing_status().begins_with("Saving take_001"), "the panel's progress: " + session.finishing_status())
	# A new take can start while the last one is written.
	check(session.start(self, modifier, player, "overlap", library_path), "Record again at once: " + session.last_error)
	check(await wait_until(func() -> bool: return finished.size() >= 1, 20.0), "take_finished after the file is written")
	check(session.stop(), "Stop the second take")
	check(await wait_until(func() -> bool: return not session.is_finishing(), 20.0), "both takes written")
	await wait_frames(2)
	check(get_node_or_null("AxisMocapTakeRecorder") == null and get_node_or_null("AxisMocapTakeSaving") == null,
			"the temporary recorders are gone")
	print("Stop returned after %.2f ms" % stop_ms)
	var animation: Animation = finished[0][1] if not finished.is_empty() else null
	if not check(animation != null, "take_finished hands over the take: " + session.last_error):
		receiver.stop()
		return
	check_eq(finished.size(), 2, "take_finished emitted once per take")
	check_eq(finished[1][0], "overlap", "the second take under its own name")
	check(animation.length > 0.3, "the take is %.2f s long" % animation.length)
	check(animation.get_track_count() > 20, "one track per driven bone (%d)" % animation.get_track_count())

	# In the player's library right away.
	check(player.has_animation("mocap/take_001"), "the player has mocap/take_001")
	check_eq(TakeSession.next_take_name(player, "mocap"), "take_002", "the next take name")
	check_eq(player.get_animation_library("mocap").resource_path, library_path, "the library in the player refers to its file")

	# Saved and reloadable.
	check(FileAccess.file_exists(library_path), "library file written")
	var reloaded := ResourceLoader.load(library_path, "AnimationLibrary", ResourceLoader.CACHE_MODE_IGNORE) as AnimationLibrary
	if not check(reloaded != null and reloaded.has_animation("take_001"), "the file holds take_001"):
		receiver.stop()
		return
	var clip := reloaded.get_animation("take_001")
	check_eq(clip.get_track_count(), animation.get_track_count(), "same tracks after reload")

	# Play back with the stream off: the reloaded clip, on a fresh player, poses the rig.
	receiver.stop()
	var track := clip.find_track(NodePath("Rig/Skeleton3D:LeftUpperArm"), Animation.TYPE_ROTATION_3D)
	if not check(track >= 0, "a rotation track for Rig/Skeleton3D:LeftUpperArm"):
		return
	var player2 := AnimationPlayer.new()
	add_child(player2)
	player2.add_animation_library("reloaded", reloaded)
	check(session.play(player2, self, "take_001") == false, "play() looks in its own library name")
	session.library_name = "reloaded"
	check(session.play(player2, self, "take_001"), "Play take: " + session.last_error)
	check(not modifier.active, "playback switches the modifier off")
	var bone := skeleton.find_bone("LeftUpperArm")
	var compared := 0
	for t in [clip.length * 0.25, clip.length * 0.5, clip.length * 0.9]:
		player2.seek(t, true)
		var expected := clip.rotation_track_interpolate(track, t)
		check_rotation(skeleton.get_bone_pose_rotation(bone), expected, 0.05, "LeftUpperArm at %.2f s follows the clip" % t)
		compared += 1
	check_eq(compared, 3, "three instants compared")
	# The clip is motion, not a still: the arm turns during the take.
	var q0 := clip.rotation_track_interpolate(track, 0.0)
	var moved := 0.0
	for i in 10:
		moved = maxf(moved, angle_deg(q0, clip.rotation_track_interpolate(track, clip.length * i / 9.0)))
	check(moved > 1.0, "the recorded arm moves (%.2f°)" % moved)
	session.stop_playback()
	check(modifier.active, "stopping playback switches the modifier back on")


func test_start_refuses_bad_input() -> void:
	var s := _scene()
	var session := TakeSession.new()
	check(not session.start(self, null, s.player, "t", library_path), "no modifier")
	check(session.last_error.contains("AxisMocapModifier3D"), "says what is missing: " + session.last_error)
	check(not session.start(self, s.modifier, null, "t", library_path), "no player")
	check(not session.start(self, s.modifier, s.player, "t", "/tmp/x.res"), "a path outside res:// and user://")
	check(not session.is_recording(), "nothing recording")
	check(get_node_or_null("AxisMocapTakeRecorder") == null, "no recorder left behind")
	check(not session.stop(), "Stop without Record does nothing")
