@tool
extends RefCounted
## The dock's recording code path, without the dock: Record creates an AxisMocapRecorder next to
## the scene, points it at a modifier and an AnimationPlayer, and starts it; Stop saves the take
## into the library file and the player's library (both done by the C++ recorder), then removes
## the recorder again. Playback switches the scene's modifiers off so the clip shows with the
## stream off, and switches them back afterwards.

signal take_finished(take_name: String, animation: Animation, library_path: String)

var recorder: AxisMocapRecorder
var take_name := ""
var library_path := ""
var library_name := "mocap"
## Also write each take as <take>.bvh next to the library (the performer's motion, Axis skeleton).
var export_bvh := false
## Path of the BVH file of the last take, or "".
var last_bvh_path := ""
var last_error := ""
var _paused_modifiers: Array[AxisMocapModifier3D] = []
var _playing_player: AnimationPlayer


func is_recording() -> bool:
	return recorder != null and recorder.is_recording()


func recorded_frames() -> int:
	return recorder.get_recorded_frames() if recorder != null else 0


## `host` is any node inside the same tree as modifier and player (the dock uses itself, so the
## temporary recorder never ends up in the user's scene file). Returns false and sets last_error.
func start(
	host: Node,
	modifier: AxisMocapModifier3D,
	player: AnimationPlayer,
	p_take_name: String,
	p_library_path: String,
	p_library_name: String = "mocap"
) -> bool:
	last_error = ""
	if is_recording():
		last_error = "Already recording."
		return false
	if modifier == null:
		last_error = "Pick the AxisMocapModifier3D to record."
		return false
	if player == null:
		last_error = "Pick the AnimationPlayer that receives the take."
		return false
	if not host.is_inside_tree() or not modifier.is_inside_tree() or not player.is_inside_tree():
		last_error = "The modifier and the AnimationPlayer must be in the open scene."
		return false
	if not p_library_path.begins_with("res://") and not p_library_path.begins_with("user://"):
		last_error = "The library path must start with res:// or user://."
		return false
	take_name = p_take_name.strip_edges()
	if take_name.is_empty():
		take_name = next_take_name(player, p_library_name)
	library_path = p_library_path
	library_name = p_library_name
	_discard_recorder()
	recorder = AxisMocapRecorder.new()
	recorder.name = "AxisMocapTakeRecorder"
	host.add_child(recorder)
	recorder.modifier = recorder.get_path_to(modifier)
	recorder.animation_player = recorder.get_path_to(player)
	recorder.library_path = library_path
	recorder.library_name = library_name
	recorder.take_name = take_name
	recorder.export_bvh = export_bvh
	last_bvh_path = ""
	# The recorder renames a take whose name is already in the library ("take_001_2").
	recorder.recording_stopped.connect(func(final_name: String, _animation: Animation) -> void: take_name = final_name)
	if not recorder.start(take_name):
		last_error = "The recorder did not start (see the Output panel)."
		_discard_recorder()
		return false
	return true


## Ends the take. Returns the Animation (already saved and added to the player's library by the
## recorder), or null.
func stop() -> Animation:
	if recorder == null:
		return null
	var player := recorder.get_node_or_null(recorder.animation_player) as AnimationPlayer
	var animation := recorder.stop()
	last_bvh_path = recorder.get_last_bvh_path()
	_discard_recorder()
	if animation == null:
		last_error = "No frames were recorded (is the stream running?)."
		return null
	take_finished.emit(take_name, animation, library_path)
	return animation


## The player's animation name for a take ("mocap/take_001").
func animation_key(p_take_name: String = "") -> String:
	var n := p_take_name if not p_take_name.is_empty() else take_name
	return n if library_name.is_empty() else "%s/%s" % [library_name, n]


## Plays a recorded take with every AxisMocapModifier3D under `scene_root` switched off, so the
## clip is what moves the rig.
func play(player: AnimationPlayer, scene_root: Node, p_take_name: String = "") -> bool:
	var key := animation_key(p_take_name)
	if player == null or not player.has_animation(key):
		last_error = "The AnimationPlayer has no animation %s." % key
		return false
	stop_playback()
	for node: Node in scene_root.find_children("*", "AxisMocapModifier3D", true, false):
		var modifier := node as AxisMocapModifier3D
		if modifier.active:
			modifier.active = false
			_paused_modifiers.append(modifier)
	_playing_player = player
	player.play(key)
	return true


func is_playing() -> bool:
	return _playing_player != null and is_instance_valid(_playing_player) and _playing_player.is_playing()


func stop_playback() -> void:
	if _playing_player != null and is_instance_valid(_playing_player):
		_playing_player.stop()
	_playing_player = null
	for modifier in _paused_modifiers:
		if is_instance_valid(modifier):
			modifier.active = true
	_paused_modifiers.clear()


## "take_001", "take_002", ...: the first name not yet in the player's library (the recorder's
## own rule, AxisMocapRecorder.free_take_name).
static func next_take_name(player: AnimationPlayer, p_library_name: String) -> String:
	var library: AnimationLibrary = null
	if player != null and player.has_animation_library(p_library_name):
		library = player.get_animation_library(p_library_name)
	return AxisMocapRecorder.free_take_name(library, "")


func _discard_recorder() -> void:
	if recorder == null:
		return
	if recorder.get_parent() != null:
		recorder.get_parent().remove_child(recorder)
	recorder.queue_free()
	recorder = null
