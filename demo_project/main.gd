extends Node3D
## Axis Mocap demo: three T-pose mannequins follow avatars 0, 1 and 2, and an A-pose rig with
## different bone axes follows the selected avatar. Live from Axis Studio at live_host:live_port;
## when no avatar has appeared after fallback_seconds, the built-in simulator takes over, sending
## BVH and Calc (the receiver's simulator_packets in main.tscn). Everything the workflow needs is
## saved in main.tscn: the mannequin scenes, each with an AxisMocapModifier3D and a MocapSkeleton
## .tres (click a modifier to see its mapping table), the receiver, the recorder and the player.
## The selected performer's hips leave a trail, and its timecode shows at the top right.
## Several machines (user args after `--`): `--stage` also serves the performers to viewers over
## ENet (port relay_port, `--relay-port=N`); `--viewer HOST` shows a stage's performers instead of
## connecting to Axis Studio (docs/user_guide.md, "Several machines").

const Mannequin := preload("res://mannequin/mannequin.gd")

@export var live_host := "127.0.0.1"
@export var live_port := 7001
@export var fallback_seconds := 1.0
@export var simulator_avatars := 3
@export var take_library_path := "user://demo_takes.res"
@export var relay_port := 7010
@export var relay_max_viewers := 32

@onready var receiver: AxisMocapReceiver = $AxisMocapReceiver
@onready var performers: Array[Mannequin] = [$Performer0, $Performer1, $Performer2]
@onready var a_rig: Mannequin = $ARig
@onready var player: AnimationPlayer = $AnimationPlayer
@onready var recorder: AxisMocapRecorder = $AxisMocapRecorder
@onready var status_label: Label = $HUD/Status
@onready var note_label: Label = $HUD/Note
@onready var timecode_label: Label = $HUD/Timecode
@onready var hips_trail: MeshInstance3D = $HipsTrail

## Hips positions of the selected performer, oldest first (at most TRAIL_POINTS, TRAIL_STEP apart).
var trail: PackedVector3Array = []
const TRAIL_POINTS := 300
const TRAIL_STEP := 0.02

var selected_avatar := 0
var fell_back := false
var last_take := ""
var _start_msec := 0
var _take_counter := 0
var _stage := false
var _viewer_host := ""


func _ready() -> void:
	var args := OS.get_cmdline_user_args()
	for i in args.size():
		var arg := args[i]
		if arg.begins_with("--port="):
			live_port = int(arg.trim_prefix("--port="))
		elif arg.begins_with("--relay-port="):
			relay_port = int(arg.trim_prefix("--relay-port="))
		elif arg == "--stage":
			_stage = true
		elif arg == "--viewer" and i + 1 < args.size():
			_viewer_host = args[i + 1]
		elif arg.begins_with("--viewer="):
			_viewer_host = arg.trim_prefix("--viewer=")
	note_label.visible = false
	recorder.recording_stopped.connect(
		func(take: String, _animation: Animation) -> void: last_take = "%s/%s" % [recorder.library_name, take]
	)
	if not _viewer_host.is_empty():
		_start_viewer()
		return
	if _stage:
		_start_stage()
	# The receiver autostarts with the scene's settings; restart it with ours.
	receiver.stop()
	receiver.simulate = false
	receiver.host = live_host
	receiver.port = live_port
	receiver.start()
	_start_msec = Time.get_ticks_msec()
	_select_avatar(0)


## Stage: an ENet server for the viewers; the receiver relays every performer to them.
func _start_stage() -> void:
	var peer := ENetMultiplayerPeer.new()
	var error := peer.create_server(relay_port, relay_max_viewers)
	if error != OK:
		push_warning("Cannot serve viewers on UDP port %d (error %d)." % [relay_port, error])
		return
	multiplayer.multiplayer_peer = peer
	receiver.relay_to_multiplayer = true


## Viewer: the performers of the stage at `_viewer_host`, through the multiplayer peer.
func _start_viewer() -> void:
	var peer := ENetMultiplayerPeer.new()
	var error := peer.create_client(_viewer_host, relay_port)
	if error != OK:
		push_warning("Cannot reach the stage at %s:%d (error %d)." % [_viewer_host, relay_port, error])
	multiplayer.multiplayer_peer = peer
	receiver.stop()
	receiver.simulate = false
	receiver.transport = AxisMocapReceiver.TRANSPORT_MULTIPLAYER
	receiver.start()
	fell_back = true # a viewer never falls back to the simulator
	_start_msec = Time.get_ticks_msec()
	_select_avatar(0)


func _process(_delta: float) -> void:
	if not fell_back and not receiver.simulate and receiver.get_avatars().is_empty():
		if Time.get_ticks_msec() - _start_msec >= int(fallback_seconds * 1000.0):
			fall_back_to_simulator()
	status_label.text = hud_text()
	timecode_label.text = timecode_text()
	_update_trail()


## Switches to the in-process simulator with several performers and shows the note.
func fall_back_to_simulator() -> void:
	fell_back = true
	receiver.stop()
	receiver.simulator_avatars = simulator_avatars
	receiver.simulate = true
	receiver.start()
	note_label.text = "Nothing answered at %s:%d within %.0f s: showing the built-in simulator (%d performers).\nStart Axis Studio's BVH broadcast (TCP %d) and restart the demo for live data." % [
		live_host, live_port, fallback_seconds, simulator_avatars, live_port]
	note_label.visible = true


func _unhandled_input(event: InputEvent) -> void:
	var key := event as InputEventKey
	if key == null or not key.pressed or key.echo:
		return
	match key.keycode:
		KEY_TAB:
			_select_avatar((selected_avatar + 1) % maxi(1, performers.size()))
		KEY_1, KEY_2, KEY_3:
			_select_avatar(key.keycode - KEY_1)
		KEY_H:
			toggle_hips_translation()
		KEY_R:
			toggle_recording()
		KEY_P:
			toggle_playback()


func _select_avatar(index: int) -> void:
	selected_avatar = clampi(index, 0, performers.size() - 1)
	a_rig.avatar_index = selected_avatar
	trail.clear()


## "TC hh:mm:ss:ff" of the selected avatar's newest frame, or dashes without a timecode.
func timecode_text() -> String:
	var tc := receiver.get_timecode(selected_avatar)
	if tc.is_empty():
		return "TC --:--:--:--"
	return "TC %02d:%02d:%02d:%02d" % [int(tc.hour), int(tc.minute), int(tc.second), int(tc.frame)]


## Extends the trail with the selected performer's hips (where its bone attachment was put, i.e.
## the modified pose) and redraws it as a line strip fading towards its oldest point.
func _update_trail() -> void:
	var hips := performers[selected_avatar].skeleton.get_node_or_null(^"Hips_attachment") as Node3D
	if hips == null:
		return
	var p := hips.global_position
	if trail.is_empty() or trail[trail.size() - 1].distance_to(p) >= TRAIL_STEP:
		trail.append(p)
		if trail.size() > TRAIL_POINTS:
			trail.remove_at(0)
	var mesh := hips_trail.mesh as ImmediateMesh
	mesh.clear_surfaces()
	if trail.size() < 2:
		return
	mesh.surface_begin(Mesh.PRIMITIVE_LINE_STRIP)
	for i in trail.size():
		mesh.surface_set_color(Color(1.0, 0.85, 0.4, float(i + 1) / trail.size()))
		mesh.surface_add_vertex(trail[i])
	mesh.surface_end()


## Between walking in place (the horizontal hips motion dropped) and the full hips translation.
func toggle_hips_translation() -> void:
	var rigs: Array[Mannequin] = performers.duplicate()
	rigs.append(a_rig)
	var in_place := not performers[0].mocap_skeleton.lock_horizontal
	for rig in rigs:
		rig.mocap_skeleton.lock_horizontal = in_place


## Starts recording the selected performer, or stops and keeps the take in the player's library.
func toggle_recording() -> void:
	if recorder.is_recording():
		# The take is finalised on a worker; recording_stopped names it (see _ready).
		recorder.stop()
		return
	_stop_playback()
	var rig := performers[selected_avatar]
	recorder.modifier = recorder.get_path_to(rig.modifier)
	recorder.animation_player = recorder.get_path_to(player)
	recorder.library_path = take_library_path
	_take_counter += 1
	recorder.start("demo_take_%03d" % _take_counter)


## Plays the last take on the performers with the live modifiers switched off.
func toggle_playback() -> void:
	if player.is_playing():
		_stop_playback()
		return
	if last_take.is_empty() or not player.has_animation(last_take):
		return
	for rig in performers:
		rig.modifier.active = false
	player.play(last_take)


func _stop_playback() -> void:
	player.stop()
	for rig in performers:
		rig.modifier.active = true


func hud_text() -> String:
	var lines := PackedStringArray()
	var state := "stopped"
	if receiver.is_running():
		if receiver.transport == AxisMocapReceiver.TRANSPORT_MULTIPLAYER and not receiver.simulate:
			state = "viewer of the stage at %s:%d%s" % [_viewer_host, relay_port,
					"" if receiver.is_source_connected() else " (waiting for its roster)"]
		elif receiver.simulate:
			state = "built-in simulator"
		elif receiver.is_source_connected():
			state = "live from %s:%d" % [receiver.host, receiver.port]
		else:
			state = "waiting for %s:%d" % [receiver.host, receiver.port]
	if _stage and receiver.relay_to_multiplayer:
		state += "; stage for %d viewer(s) on UDP %d" % [multiplayer.get_peers().size(), relay_port]
	lines.append("Axis Mocap demo: %s   (%d fps)" % [state, Engine.get_frames_per_second()])
	var avatars := receiver.get_avatars()
	if avatars.is_empty():
		lines.append("No avatars yet")
	for a: Dictionary in avatars:
		var mark := "▶" if int(a.index) == selected_avatar else " "
		lines.append("%s avatar %d  %-10s %5.1f fps  Calc %5.1f fps  latency %5.1f ms  missing %d" % [
			mark, int(a.index), String(a.name), float(a.fps), float(a.calc_fps), float(a.latency_ms),
			int(a.frames_missing)])
	lines.append("Selected avatar %d (the A-pose rig follows it; its hips leave the trail)" % selected_avatar)
	var in_place: bool = performers[0].mocap_skeleton.lock_horizontal
	lines.append("Hips translation: %s" % ("in place (H: full)" if in_place else "full (H: in place)"))
	if recorder.is_recording():
		lines.append("● REC %s  %d frames" % [recorder.take_name, recorder.get_recorded_frames()])
	elif player.is_playing():
		lines.append("▶ playing %s (modifiers off)" % last_take)
	elif not last_take.is_empty():
		lines.append("Last take: %s (saved to %s)" % [last_take, take_library_path])
	lines.append("Keys: Tab / 1-3 avatar   H hips translation   R record / stop   P play last take")
	return "\n".join(lines)
