# A viewer process of the relay tests (tests/godot/tests/test_relay.gd): joins a stage over ENet
# (or WebSocket), drives the Axis rig from an AxisMocapReceiver on TRANSPORT_MULTIPLAYER, and
# writes what its rig showed per frame index, its relay stats and a timeline to a JSON file.
#   godot --headless --path tests/godot/project -s res://relay_viewer.gd -- \
#       --port N [--ws] [--compress] [--seconds S] [--stop-file F] [--out file.json] [--hostile]
# It quits after S seconds, or once the file F exists.
# --hostile: a peer that sends crafted packets (wrong sizes, bad slots, NaN rosters, a flood) to
# every other peer instead of viewing.
extends SceneTree

const RelayCase := preload("res://relay_case.gd")

var args := {}
var receiver: AxisMocapReceiver
var skeleton: Skeleton3D
var modifier: AxisMocapModifier3D
var samples := {}          # frame index -> [local rotations (x, y, z, w per bone), hips position]
var applied := {}          # frame index -> wall-clock time (s) the rig first showed it
var timeline: Array = []   # [ms since start, poses rebuilt, frames missing]
var index_before := -1     # frame index read before the modifiers ran this frame
var started_ms := 0
var roster_poses := -1     # relay_poses when the first roster was seen
var roster_ms := -1
var moved_poses := -1      # relay_poses when the rig first moved
var moved_ms := -1
var hostile_sent := 0
var done := false


func _initialize() -> void:
	var user := OS.get_cmdline_user_args()
	var i := 0
	while i < user.size():
		var key := user[i].trim_prefix("--")
		if i + 1 < user.size() and not user[i + 1].begins_with("--"):
			args[key] = user[i + 1]
			i += 2
		else:
			args[key] = true
			i += 1
	Engine.max_fps = 240
	started_ms = Time.get_ticks_msec()
	var port := int(args.get("port", "0"))
	var peer: MultiplayerPeer
	if args.has("ws"):
		var ws := WebSocketMultiplayerPeer.new()
		ws.create_client("ws://127.0.0.1:%d" % port)
		peer = ws
	else:
		var enet := ENetMultiplayerPeer.new()
		enet.create_client("127.0.0.1", port)
		if args.has("compress"):
			enet.host.compress(ENetConnection.COMPRESS_RANGE_CODER)
		peer = enet
	get_multiplayer().multiplayer_peer = peer
	if args.has("hostile"):
		return
	receiver = AxisMocapReceiver.new()
	receiver.transport = AxisMocapReceiver.TRANSPORT_MULTIPLAYER
	receiver.publish_xr_trackers = false
	root.add_child(receiver)
	modifier = RelayCase.add_driven_rig(root, receiver, _on_skeleton_updated)
	skeleton = modifier.get_skeleton()


func _on_skeleton_updated() -> void:
	var sample := RelayCase.sample_rig(receiver, modifier, index_before)
	if sample.is_empty():
		return
	if moved_ms < 0:
		moved_ms = Time.get_ticks_msec() - started_ms
		moved_poses = int(receiver.get_stats()["relay_poses"])
	if not applied.has(index_before) and applied.size() < 20000:
		applied[index_before] = sample[2]
	if samples.size() < 400 and not samples.has(index_before):
		samples[index_before] = sample


func _send_hostile() -> void:
	var mp := get_multiplayer() as SceneMultiplayer
	if mp.multiplayer_peer.get_connection_status() != MultiplayerPeer.CONNECTION_CONNECTED:
		return
	var packets: Array[PackedByteArray] = []
	var pose := PackedByteArray()
	pose.resize(292)
	pose[0] = 0xA3 # a pose packet of slot 0 with every rotation code invalid
	for k in range(10, 292):
		pose[k] = 0xff
	packets.append(pose)
	var short := pose.slice(0, 40)
	packets.append(short) # wrong size
	var bad_slot := pose.duplicate()
	bad_slot[1] = 200
	packets.append(bad_slot) # a slot no roster lists
	var roster := PackedByteArray([0xA2, 1, 0, 2, 0, 0, 0xc0, 0x7f, 1]) # rate NaN, one avatar cut short
	packets.append(roster)
	packets.append(PackedByteArray([0x00])) # not a relay packet
	for p in packets:
		mp.send_bytes(p, 0, MultiplayerPeer.TRANSFER_MODE_RELIABLE)
		hostile_sent += 1
	for k in 200: # a flood, on the unreliable channel
		mp.send_bytes(pose, 0, MultiplayerPeer.TRANSFER_MODE_UNRELIABLE)
		hostile_sent += 1


func _process(_delta: float) -> bool:
	var now := Time.get_ticks_msec() - started_ms
	if now > float(args.get("seconds", "5")) * 1000.0 or (args.has("stop-file") and now % 50 < 10
			and FileAccess.file_exists(String(args["stop-file"]))):
		_finish()
		return true
	if args.has("hostile"):
		if now > 500 and hostile_sent < 4000:
			_send_hostile()
		return false
	var stats := receiver.get_stats()
	if roster_ms < 0 and int(stats["relay_rosters"]) > 0:
		roster_ms = now
		roster_poses = int(stats["relay_poses"])
	var avatars := receiver.get_avatars()
	if not avatars.is_empty():
		var missing := 0
		for a in avatars:
			missing += int(a["frames_missing"])
		timeline.append([now, int(stats["relay_poses"]), missing])
	index_before = RelayCase.frame_index(receiver)
	return false


func _finish() -> void:
	if done:
		return
	done = true
	var out := {"hostile_sent": hostile_sent}
	if receiver != null:
		out["stats"] = receiver.get_stats()
		out["skeleton_kind"] = receiver.skeleton_kind
		out["avatars"] = receiver.get_avatars()
		out["samples"] = samples
		out["applied"] = applied
		out["timeline"] = timeline
		out["roster_ms"] = roster_ms
		out["roster_poses"] = roster_poses
		out["moved_ms"] = moved_ms
		out["moved_poses"] = moved_poses
	# Written beside, then renamed: the stage waits for the file to exist, and must never read
	# one half-written.
	var path := String(args.get("out", "user://relay_viewer.json"))
	var file := FileAccess.open(path + ".part", FileAccess.WRITE)
	if file != null:
		file.store_string(JSON.stringify(out))
		file.close()
		DirAccess.rename_absolute(path + ".part", path)
