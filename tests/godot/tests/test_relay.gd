# The multiplayer relay with real processes (issue 23): this process is the stage (the simulator as
# the source, an ENet or WebSocket server on loopback, the receiver's relay_to_multiplayer), and
# headless Godot viewers (res://relay_viewer.gd) join it, each driving the same Axis rig from a
# receiver on TRANSPORT_MULTIPLAYER. Every viewer's rig must match the stage's for the same frame
# index (every bone within 0.05°, the hips within 0.5 mm); a late joiner moves with the first pose
# after its roster; a killed viewer leaves the others at full rate; a hostile peer's crafted packets
# change nothing and are counted.
extends "res://relay_case.gd"

const RATE := 60


## Every bone of a viewer's rig against the stage's rig for the same frame indices, within
## `tolerance_deg`. Returns [compared frames, worst bone degrees, worst hips metres].
func compare_rigs(result: Dictionary, label: String, tolerance_deg: float = 0.05) -> Array:
	var samples: Dictionary = result.get("samples", {})
	var compared := 0
	var worst_deg := 0.0
	var worst_m := 0.0
	var worst_bone := -1
	for key in samples:
		var index := int(key)
		if not stage_samples.has(index):
			continue
		var mine: Array = samples[key]
		var theirs: Array = stage_samples[index]
		var a: Array = mine[0]
		var b: Array = theirs[0]
		for bone in a.size() / 4:
			var qa := Quaternion(a[4 * bone], a[4 * bone + 1], a[4 * bone + 2], a[4 * bone + 3])
			var qb := Quaternion(b[4 * bone], b[4 * bone + 1], b[4 * bone + 2], b[4 * bone + 3])
			var deg := angle_deg(qa, qb)
			if deg > worst_deg:
				worst_deg = deg
				worst_bone = bone
		var ha := Vector3(mine[1][0], mine[1][1], mine[1][2])
		var hb := Vector3(theirs[1][0], theirs[1][1], theirs[1][2])
		worst_m = maxf(worst_m, ha.distance_to(hb))
		compared += 1
	var worst_name := skeleton.get_bone_name(worst_bone) if worst_bone >= 0 else ""
	print("    (%s: %d frames compared, worst bone %.4f° (%s), hips %.4f mm)" % [label, compared, worst_deg, worst_name, worst_m * 1000.0])
	check(compared >= 30, "%s: at least 30 frames compared with the stage (got %d)" % [label, compared])
	check(worst_deg <= tolerance_deg,
			"%s: every bone within %.2f° of the stage's (worst %.4f°)" % [label, tolerance_deg, worst_deg])
	check(worst_m <= 0.0005, "%s: the hips within 0.5 mm of the stage's (worst %.4f mm)" % [label, worst_m * 1000.0])
	return [compared, worst_deg, worst_m]


## Poses rebuilt over the last `window_ms` of a viewer's run, as a share of the stream rate.
func tail_rate(result: Dictionary, window_ms: int) -> float:
	var timeline: Array = result.get("timeline", [])
	if timeline.size() < 2:
		return 0.0
	var last: Array = timeline[timeline.size() - 1]
	var first: Array = last
	for entry in timeline:
		if int(last[0]) - int(entry[0]) <= window_ms:
			first = entry
			break
	var span_ms := int(last[0]) - int(first[0])
	if span_ms <= 0:
		return 0.0
	return float(int(last[1]) - int(first[1])) / (float(span_ms) / 1000.0 * RATE)


func test_enet_stage_and_viewers() -> void:
	set_main_loop_fps(120)
	var port := start_stage(false, false, 1, RATE)
	if not check(port > 0, "the ENet server listens on 127.0.0.1"):
		return
	check(await wait_until(func(): return receiver.get_avatars().size() > 0, 5.0), "the stage streams")
	var paths := []
	var viewer_pids := []
	for i in 4:
		paths.append(out_path("viewer%d" % i))
		viewer_pids.append(spawn_viewer(port, paths[i], 12.0))
	check(viewer_pids.all(func(p): return p > 0), "4 viewers started")
	check(await wait_until(func(): return peer_count() >= 4, 20.0), "4 viewers connected (%d)" % peer_count())
	# The hostile peer and the late joiner come once the viewers are streaming.
	await wait_until(func(): return false, 1.0)
	var hostile_path := out_path("hostile")
	spawn_viewer(port, hostile_path, 5.0, ["--hostile"])
	var late_path := out_path("late")
	spawn_viewer(port, late_path, 5.0)
	check(await wait_until(func(): return peer_count() >= 6, 20.0), "the hostile peer and the late joiner connected")
	await wait_until(func(): return false, 1.0)
	OS.kill(viewer_pids[0]) # mid-stream: the others must not notice
	var stage_sent_at_kill: int = receiver.get_stats()["relay_sent"]
	var results: Array = await read_results([paths[1], paths[2], paths[3], late_path, hostile_path])
	var stats := receiver.get_stats()
	print("    (stage: %d pose packets sent, %d queued, %d send overflows, %d roster revisions)"
			% [stats["relay_sent"], stats["relay_queued"], stats["relay_send_overflows"], stats["relay_roster_revisions"]])
	check_eq(stats["relay_send_overflows"], 0, "the stage's outbox never overflowed")
	check(int(stats["relay_sent"]) > stage_sent_at_kill, "the stage kept sending after the kill")
	check_eq(stats["relay_roster_revisions"], 1, "one roster for the whole run (sent on change only)")
	var hostile = results[4]
	var hostile_sent := 0
	if check(hostile != null, "the hostile peer reported"):
		hostile_sent = int(hostile["hostile_sent"])
		check(hostile_sent > 100, "the hostile peer sent crafted packets (%d)" % hostile_sent)
	for r in 3:
		var label := "viewer %d" % (r + 1)
		var result = results[r]
		if not check(result != null, "%s wrote its result" % label):
			continue
		compare_rigs(result, label)
		var vs: Dictionary = result["stats"]
		var rate := tail_rate(result, 2000)
		print("    (%s: %d poses, %d rejected from other peers, %d malformed, %d awaiting roster, rate over the last 2 s %.0f%%, %d frames missing)"
				% [label, vs["relay_poses"], vs["relay_rejected_sender"], vs["relay_malformed"], vs["relay_awaiting_roster"],
				rate * 100.0, result["avatars"][0]["frames_missing"] if result["avatars"].size() > 0 else -1])
		check(rate >= 0.9, "%s: full rate after viewer 0 was killed (%.0f%%)" % [label, rate * 100.0])
		check(int(vs["relay_rejected_sender"]) > 0, "%s: the hostile peer's packets were counted as rejected" % label)
		check(int(vs["relay_rejected_sender"]) <= hostile_sent, "%s: only the hostile packets were rejected" % label)
		check_eq(vs["relay_malformed"], 0, "%s: nothing from the stage was malformed" % label)
		check_eq(vs["decode_errors"], 0, "%s: no decode errors" % label)
		if result["avatars"].size() > 0:
			# Pose packets go unreliable (UDP): with seven Godot processes on a small machine and the
			# hostile flood crossing the server, a viewer's socket may drop a few (0 to 8 of about
			# 720 seen here). What is lost is counted, never shown: at most 2% of the stream.
			var missing := int(result["avatars"][0]["frames_missing"])
			check(missing <= maxi(3, int(vs["relay_poses"]) / 50),
					"%s: at most 2%% of the frames missing (%d of %d)" % [label, missing, vs["relay_poses"]])
	var late = results[3]
	if check(late != null, "the late joiner wrote its result"):
		compare_rigs(late, "late joiner")
		print("    (late joiner: roster at %d ms (%d poses), rig moving at %d ms (%d poses))"
				% [late["roster_ms"], late["roster_poses"], late["moved_ms"], late["moved_poses"]])
		check(int(late["roster_ms"]) >= 0, "the late joiner got the roster")
		check(int(late["moved_ms"]) >= 0, "the late joiner's rig moved")
		check(int(late["moved_poses"]) - int(late["roster_poses"]) <= 2,
				"the late joiner moved with the first pose after the roster (%d poses later)"
				% (int(late["moved_poses"]) - int(late["roster_poses"])))


func test_websocket_viewer() -> void:
	set_main_loop_fps(120)
	var port := start_stage(true, false, 1, RATE)
	if not check(port > 0, "the WebSocket server listens on 127.0.0.1"):
		return
	check(await wait_until(func(): return receiver.get_avatars().size() > 0, 5.0), "the stage streams")
	var path := out_path("ws_viewer")
	check(spawn_viewer(port, path, 4.0, ["--ws"]) > 0, "the viewer started")
	var results: Array = await read_results([path])
	if check(results[0] != null, "the WebSocket viewer wrote its result"):
		compare_rigs(results[0], "WebSocket viewer")
		check_eq(results[0]["stats"]["relay_malformed"], 0, "nothing malformed over WebSocket")


# The stage's skeleton kind is a viewer's session configuration: the viewer follows its roster,
# which restarts its session, and poses every frame after with the stage's skeleton.
func test_viewer_follows_the_stage_skeleton_kind() -> void:
	set_main_loop_fps(120)
	var port := start_stage(false, false, 1, RATE, AxisMocapReceiver.SKELETON_AXIS_NEURON)
	if not check(port > 0, "the ENet server listens on 127.0.0.1"):
		return
	check(await wait_until(func(): return receiver.get_avatars().size() > 0, 5.0), "the stage streams")
	var path := out_path("neuron_viewer")
	check(spawn_viewer(port, path, 4.0) > 0, "the viewer started")
	var results: Array = await read_results([path])
	if check(results[0] != null, "the viewer wrote its result"):
		check_eq(int(results[0]["skeleton_kind"]), AxisMocapReceiver.SKELETON_AXIS_NEURON, "the viewer took the stage's kind")
		# Both drive the Axis Studio rig from an Axis Neuron stream, where the retarget of a bone
		# can combine the quantisation errors of several stream bones (the Neck: 0.07° seen, where
		# an Axis Studio stream keeps each bone within 0.05°). With the wrong skeleton the viewer
		# would have no rig pose, or one degrees away.
		compare_rigs(results[0], "Axis Neuron viewer", 0.1)
