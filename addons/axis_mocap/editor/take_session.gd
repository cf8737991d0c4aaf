@tool
extends RefCounted
## The dock's recording code path, without the dock: Record creates an AxisMocapRecorder next to
## the scene, points it at a modifier and an AnimationPlayer, and starts it; Stop saves the take
## into the library file and the player's library (both done by the C++ recorder), then removes
## the recorder again. Playback switches the scene's modifiers off so the clip shows with the
## stream off, and switches them back afterwards.

signal take_finished(take_name: String, animation: Animation, library_path: String)
## The take could not be saved (its Animation is still in the player's library).
signal take_failed(take_name: String, reason: String)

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
## Recorders whose take is still being finalised, oldest first.
var _finishing: Array[AxisMocapRecorder] = []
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
	_watch(recorder)
	if not recorder.start(take_name):
		last_error = "The recorder did not start (see the Output panel)."
		_discard_recorder()
		return false
	return true


## Ends the take at once. Returns false (and sets last_error) when nothing was recording;
## take_finished (or take_failed) follows when the recorder has saved it.
func stop() -> bool:
	if recorder == null:
		return false
	var finishing := recorder
	recorder = null
	if finishing.get_recorded_frames() == 0 or not finishing.stop():
		last_error = "No frames were recorded (is the stream running?)."
		_free_recorder(finishing)
		return false
	finishing.name = "AxisMocapTakeSaving"
	_finishing.append(finishing)
	return true


## Whether a stopped take is still being written.
func is_finishing() -> bool:
	return not _finishing.is_empty()


## "Saving take_003… 40%" for the panel, or "" when no take is being written.
func finishing_status() -> String:
	if _finishing.is_empty():
		return ""
	var r := _finishing[0]
	var names := r.get_finalizing_takes()
	var name := names[0] if not names.is_empty() else String(r.take_name)
	var more := " (+%d)" % (_finishing.size() - 1) if _finishing.size() > 1 else ""
	return "Saving %s… %d%%%s" % [name, int(r.get_finalize_progress() * 100.0), more]


## Blocks until every stopped take is saved (the panel closing, the scene changing).
func finish_all() -> void:
	for r in _finishing.duplicate():
		r.wait_for_saves()


func _watch(r: AxisMocapRecorder) -> void:
	var lib_path := library_path
	var take := {"name": take_name, "animation": null}
	# The recorder renames a take whose name is already in the library ("take_001_2").
	r.recording_stopped.connect(
		func(final_name: String, animation: Animation) -> void:
			take["name"] = final_name
			take["animation"] = animation
			if recorder == null:  # not while the next take records under its own name
				take_name = final_name
			last_bvh_path = r.get_last_bvh_path()
	)
	r.take_saved.connect(
		func(path: String) -> void:
			if path == lib_path:
				take_finished.emit(take["name"], take["animation"], lib_path)
				_done(r)
	)
	r.take_save_failed.connect(
		func(_path: String, reason: String) -> void:
			last_error = reason
			take_failed.emit(take["name"], reason)
			_done(r)
	)


func _done(r: AxisMocapRecorder) -> void:
	_finishing.erase(r)
	_free_recorder.call_deferred(r)  # not inside its own signal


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
	_free_recorder(recorder)
	recorder = null


func _free_recorder(r: AxisMocapRecorder) -> void:
	if not is_instance_valid(r):
		return
	if r.get_parent() != null:
		r.get_parent().remove_child(r)
	r.queue_free()
