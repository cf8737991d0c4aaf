# Base class of the relay tests (tests/godot/tests/test_relay.gd, test_bench_relay.gd): this
# process is the stage (the simulator receiver relaying, a multiplayer server on loopback, the
# Axis rig), and viewers are headless Godot processes running res://relay_viewer.gd. Kills what it
# started and puts the tree's multiplayer back offline when the test ends.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")

var pids: Array[int] = []
var receiver: AxisMocapReceiver
var skeleton: Skeleton3D
var modifier: AxisMocapModifier3D
## Frame index of avatar 0 -> [local rotations (x, y, z, w per bone), hips position, wall-clock s]
## of the stage's own rig when it showed that frame.
var stage_samples := {}
var _index_before := -1


## The Axis rig under `parent`, driven by an AxisMocapModifier3D following `p_receiver`'s avatar
## 0 on the main thread (the mailbox the frame index comes from, so a sample is exact). Returns the
## modifier; `on_updated` is connected to the skeleton's skeleton_updated.
static func add_driven_rig(parent: Node, p_receiver: AxisMocapReceiver, on_updated: Callable) -> AxisMocapModifier3D:
	var rig := Rigs.axis_rig()
	parent.add_child(rig)
	var mocap := MocapSkeleton.new()
	mocap.hips_mode = MocapSkeleton.HIPS_ON
	mocap.auto_map(rig)
	var driver := AxisMocapModifier3D.new()
	driver.mocap_skeleton = mocap
	driver.retarget_on_receive_thread = false
	rig.add_child(driver)
	driver.receiver = driver.get_path_to(p_receiver)
	rig.skeleton_updated.connect(on_updated)
	return driver


## The newest frame index of avatar 0, or -1.
static func frame_index(p_receiver: AxisMocapReceiver) -> int:
	var avatars := p_receiver.get_avatars()
	return -1 if avatars.is_empty() else int(avatars[0]["last_frame_index"])


## What a rig shows, when `index_before` (read before the modifiers ran) still holds after them:
## [rotations, hips, wall-clock time], else [] (a frame arrived meanwhile: which one it shows is
## not known).
static func sample_rig(p_receiver: AxisMocapReceiver, driver: AxisMocapModifier3D, index_before: int) -> Array:
	if index_before < 0 or frame_index(p_receiver) != index_before or not driver.has_pose():
		return []
	var rig := driver.get_skeleton()
	var rotations := []
	for b in rig.get_bone_count():
		var q := rig.get_bone_pose_rotation(b)
		rotations.append_array([q.x, q.y, q.z, q.w])
	var hips := rig.get_bone_pose_position(0)
	return [rotations, [hips.x, hips.y, hips.z], Time.get_unix_time_from_system()]


func _exit_tree() -> void:
	kill_viewers()
	get_multiplayer().multiplayer_peer = OfflineMultiplayerPeer.new()


func _process(_delta: float) -> void:
	if receiver != null and receiver.is_inside_tree():
		_index_before = frame_index(receiver)


func _on_stage_rig_updated() -> void:
	# stop_stage() drops the receiver at once; its rig, freed at the end of the frame, may still
	# update once.
	if receiver == null:
		return
	if not stage_samples.has(_index_before):
		var sample := sample_rig(receiver, modifier, _index_before)
		if not sample.is_empty():
			stage_samples[_index_before] = sample


func free_port() -> int:
	var udp := PacketPeerUDP.new()
	udp.bind(0, "127.0.0.1")
	var port := udp.get_local_port()
	udp.close()
	return port


## The stage: a server on 127.0.0.1 (ENet, or WebSocket), the simulator receiver relaying
## `performers` at `rate` Hz with skeleton `kind`, the Axis rig on avatar 0. Returns the port, 0
## when it cannot listen.
func start_stage(
	websocket: bool,
	compress: bool,
	performers: int = 1,
	rate: int = 60,
	kind: AxisMocapReceiver.SkeletonKind = AxisMocapReceiver.SKELETON_AXIS_STUDIO
) -> int:
	var port := free_port()
	if websocket:
		var ws := WebSocketMultiplayerPeer.new()
		if ws.create_server(port, "127.0.0.1") != OK:
			return 0
		get_multiplayer().multiplayer_peer = ws
	else:
		var enet := ENetMultiplayerPeer.new()
		enet.set_bind_ip("127.0.0.1")
		if enet.create_server(port, 32) != OK:
			return 0
		if compress:
			enet.host.compress(ENetConnection.COMPRESS_RANGE_CODER)
		get_multiplayer().multiplayer_peer = enet
	receiver = AxisMocapReceiver.new()
	receiver.simulate = true
	receiver.simulator_rate = rate
	receiver.simulator_avatars = performers
	receiver.skeleton_kind = kind
	receiver.relay_to_multiplayer = true
	receiver.publish_xr_trackers = false
	add_child(receiver)
	modifier = add_driven_rig(self, receiver, _on_stage_rig_updated)
	skeleton = modifier.get_skeleton()
	stage_samples.clear()
	return port


func stop_stage() -> void:
	receiver.queue_free()
	skeleton.queue_free()
	receiver = null
	get_multiplayer().multiplayer_peer = OfflineMultiplayerPeer.new()
	await wait_frames(3)


## A file path under user://relay for a viewer's result (removed first).
func out_path(tag: String) -> String:
	var dir := ProjectSettings.globalize_path("user://relay")
	DirAccess.make_dir_recursive_absolute(dir)
	var path := dir.path_join("%s_%d.json" % [tag, OS.get_process_id()])
	DirAccess.remove_absolute(path)
	return path


## Starts a viewer process (res://relay_viewer.gd) on `port`; returns its pid (<= 0: not started).
func spawn_viewer(port: int, out: String, seconds: float, extra: Array = []) -> int:
	var args := PackedStringArray(["--headless", "--path", ProjectSettings.globalize_path("res://"),
			"-s", "res://relay_viewer.gd", "--", "--port", str(port), "--seconds", str(seconds), "--out", out])
	args.append_array(PackedStringArray(extra))
	var pid := OS.create_process(OS.get_executable_path(), args)
	if pid > 0:
		pids.append(pid)
	return pid


func kill_viewers() -> void:
	for pid in pids:
		if OS.is_process_running(pid):
			OS.kill(pid)
	pids.clear()


func peer_count() -> int:
	return get_multiplayer().get_peers().size()


## Waits (bounded) until every file exists, then parses them; a missing one is null.
func read_results(paths: Array, timeout_s: float = 40.0) -> Array:
	await wait_until(func(): return paths.all(func(p): return FileAccess.file_exists(p)), timeout_s)
	await wait_frames(5)
	var results := []
	for p in paths:
		results.append(JSON.parse_string(FileAccess.get_file_as_string(p)) if FileAccess.file_exists(p) else null)
	return results
