# AxisMocapReceiver against the in-process simulator and unreachable TCP servers.
extends "res://test_case.gd"


func make_receiver(simulate := true) -> AxisMocapReceiver:
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = simulate
	receiver.simulator_rate = 60
	return receiver


func test_simulator_connects_and_avatar_appears() -> void:
	var receiver := make_receiver()
	var connected := record_signal(receiver.connected)
	var added := record_signal(receiver.avatar_added)
	add_child(receiver) # autostart
	check(receiver.is_running(), "running after entering the tree with autostart")
	check(await wait_until(func(): return receiver.get_avatars().size() > 0), "an avatar appeared")
	check(await wait_until(func(): return added.size() > 0), "avatar_added fired")
	check_eq(connected.size(), 1, "connected fired once")
	check(receiver.is_source_connected(), "source connected")
	if added.size() > 0:
		check_eq(added[0], [0, "chr00"], "avatar_added arguments")
	var avatars := receiver.get_avatars()
	check_eq(avatars.size(), 1, "one avatar")
	if avatars.size() == 1:
		var a: Dictionary = avatars[0]
		check_eq(a["index"], 0, "avatar index")
		check_eq(a["name"], "chr00", "avatar name")
		for key in ["fps", "frames_missing", "latency_ms", "jitter_ms", "last_frame_index", "calc_fps",
				"calc_frames_missing", "calc_jitter_ms", "calc_last_frame_index"]:
			check(a.has(key), "avatar entry has " + key)
	check(await wait_until(func(): return receiver.get_stats()["frames"] >= 10), "frames counted in stats")


## The simulator sending BVH and Calc for one avatar, as Axis Studio does with both broadcasts on:
## "fps" is the motion rate and "calc_fps" the Calc rate, each the simulator's rate, never the sum.
func test_bvh_and_calc_rates_are_apart() -> void:
	var receiver := make_receiver()
	receiver.simulator_packets = AxisMocapReceiver.SIMULATOR_PACKETS_BVH_AND_CALC
	add_child(receiver)
	var rated := func() -> bool:
		var avatars := receiver.get_avatars()
		return avatars.size() > 0 and avatars[0]["fps"] > 0.0 and avatars[0]["calc_fps"] > 0.0
	check(await wait_until(rated, 5.0), "both rates measured")
	var a: Dictionary = receiver.get_avatars()[0]
	var rate := float(receiver.simulator_rate)
	# Both kinds counted together read twice the rate; a quarter of it leaves room for a busy
	# machine and still tells the two apart.
	check_near(a["fps"], rate, rate / 4, "fps is the BVH rate")
	check_near(a["calc_fps"], rate, rate / 4, "calc_fps is the Calc rate")
	check_eq(a["frames_missing"], 0, "no BVH frame missing")
	check_eq(a["calc_frames_missing"], 0, "no Calc frame missing (interleaved with BVH, no false gaps)")
	receiver.stop()


func test_bone_transforms_move_and_global_is_fk_of_local() -> void:
	var receiver := make_receiver()
	add_child(receiver)
	await wait_until(func(): return receiver.get_avatars().size() > 0)
	var first := receiver.get_bone_transform(0, 1)
	var changed: bool = await wait_until(func(): return not receiver.get_bone_transform(0, 1).is_equal_approx(first))
	check(changed, "RightUpLeg local transform changes as the walk goes on")
	receiver.stop() # freezes the newest frame: mailboxes stay readable after stop()
	var parents := AxisMocapReceiver.get_bone_parents(AxisMocapReceiver.SKELETON_AXIS_STUDIO)
	check_eq(parents.size(), 59, "59 parents")
	check_eq(AxisMocapReceiver.get_bone_names(AxisMocapReceiver.SKELETON_AXIS_STUDIO).size(), 59, "59 bone names")
	var globals: Array[Transform3D] = []
	for i in 59:
		var local := receiver.get_bone_transform(0, i)
		var expected := local if parents[i] < 0 else globals[parents[i]] * local
		globals.append(expected)
		var actual := receiver.get_bone_global_transform(0, i)
		check(actual.origin.distance_to(expected.origin) < 1e-4, "bone %d global origin is FK of locals" % i)
		check_rotation(actual.basis.get_rotation_quaternion(), expected.basis.get_rotation_quaternion(), 0.01,
				"bone %d global rotation is FK of locals" % i)
	var hips := receiver.get_bone_global_transform(0, 0)
	check(hips.origin.y > 0.5 and hips.origin.y < 1.5, "hips height in metres, got %s" % str(hips.origin))


func test_stop_and_start() -> void:
	var receiver := make_receiver()
	var connected := record_signal(receiver.connected)
	var disconnected := record_signal(receiver.disconnected)
	var added := record_signal(receiver.avatar_added)
	add_child(receiver)
	check(await wait_until(func(): return added.size() == 1), "first session: avatar added")
	receiver.stop()
	check(not receiver.is_running(), "not running after stop()")
	check(not receiver.is_source_connected(), "not connected after stop()")
	check_eq(disconnected.size(), 1, "disconnected fired on stop()")
	var frames_after_stop: int = receiver.get_stats()["frames"]
	await wait_frames(10)
	check_eq(receiver.get_stats()["frames"], frames_after_stop, "no frames while stopped")
	check(receiver.start(), "start() again")
	check(receiver.is_running(), "running after start()")
	check(await wait_until(func(): return added.size() == 2), "second session: avatar added again")
	check_eq(connected.size(), 2, "connected fired for each session")
	check(await wait_until(func(): return receiver.get_stats()["frames"] > 5), "frames flow again")


func test_two_simulated_avatars() -> void:
	var receiver := make_receiver()
	receiver.simulator_avatars = 2
	add_child(receiver)
	check(await wait_until(func(): return receiver.get_avatars().size() == 2), "two avatars")
	var names := []
	for a in receiver.get_avatars():
		names.append(a["name"])
	names.sort()
	check_eq(names, ["chr00", "chr01"], "avatar names")


func test_exit_tree_stops_and_reenter_restarts() -> void:
	var receiver := make_receiver()
	add_child(receiver)
	await wait_until(func(): return receiver.get_avatars().size() > 0)
	remove_child(receiver)
	check(not receiver.is_running(), "stopped on exit tree")
	add_child(receiver)
	check(receiver.is_running(), "autostart again on enter tree")
	receiver.queue_free()
	await wait_frames(2)


func test_autostart_off_waits_for_start() -> void:
	var receiver := make_receiver()
	receiver.autostart = false
	add_child(receiver)
	await wait_frames(5)
	check(not receiver.is_running(), "autostart = false: not running")
	check_eq(receiver.get_avatars().size(), 0, "no avatars before start()")
	check_eq(receiver.get_bone_transform(0, 0), Transform3D(), "identity before any frame")
	check(receiver.get_calc_frame(0).is_empty(), "no calc frame")
	check(receiver.get_timecode(0).is_empty(), "no timecode")


func _max_frame_time_while_connecting(host: String, port: int, seconds: float) -> Dictionary:
	var receiver := make_receiver(false)
	receiver.host = host
	receiver.port = port
	receiver.autostart = false
	receiver.reconnect_interval = 0.05
	var errors := record_signal(receiver.error_occurred)
	add_child(receiver)
	var t0 := Time.get_ticks_usec()
	receiver.start()
	var start_ms := (Time.get_ticks_usec() - t0) / 1000.0
	var worst := 0.0
	var frames := 0
	var last := Time.get_ticks_usec()
	var end := last + int(seconds * 1e6)
	while Time.get_ticks_usec() < end:
		await get_tree().process_frame
		var now := Time.get_ticks_usec()
		worst = maxf(worst, (now - last) / 1000.0)
		last = now
		frames += 1
	var result := {"start_ms": start_ms, "worst_ms": worst, "frames": frames,
			"connected": receiver.is_source_connected(), "errors": errors.size()}
	t0 = Time.get_ticks_usec()
	receiver.stop()
	result["stop_ms"] = (Time.get_ticks_usec() - t0) / 1000.0
	receiver.queue_free()
	return result


func _closed_port() -> int:
	# A port that was just free: bind-and-release through a UDP socket is not enough for TCP, so
	# take one from a TCP server and stop it again.
	var server := TCPServer.new()
	server.listen(0, "127.0.0.1")
	var port := server.get_local_port()
	server.stop()
	return port


# The worst frame must stay far below the 1 s connect timeout: a blocking connect on the main
# thread would show up as one frame of about a second (generous bound, not a benchmark).
func test_unreachable_hosts_do_not_stall_frames() -> void:
	# Only loopback is ever a target here: a closed port refuses at once, and a server that
	# listens but never accepts nor sends stands in for a half-open or blackholed Axis Studio.
	var silent := TCPServer.new()
	silent.listen(0, "127.0.0.1")
	var targets := [["127.0.0.1", _closed_port(), false], ["127.0.0.1", silent.get_local_port(), true]]
	for target in targets:
		var r: Dictionary = await _max_frame_time_while_connecting(target[0], target[1], 1.5)
		var label := "%s:%d%s" % [target[0], target[1], " (silent server)" if target[2] else ""]
		print("    (connecting to %s: start %.2f ms, worst frame %.2f ms over %d frames, stop %.2f ms)"
				% [label, r["start_ms"], r["worst_ms"], r["frames"], r["stop_ms"]])
		if not target[2]:
			check(not r["connected"], label + " is not connected")
		check(r["start_ms"] < 100.0, "%s start() returned in %.1f ms" % [label, r["start_ms"]])
		check(r["worst_ms"] < 250.0, "%s worst frame %.1f ms over %d frames" % [label, r["worst_ms"], r["frames"]])
		check(r["stop_ms"] < 500.0, "%s stop() joined in %.1f ms" % [label, r["stop_ms"]])
		check(r["frames"] > 10, "%s frames kept coming (%d)" % [label, r["frames"]])
	silent.stop()


## A UDP port another program holds is reported once, by start() failing with one warning and one
## error_occurred naming the port; the receiver does not retry it (which would repeat the message
## every reconnect_interval in the user's Output panel).
func test_busy_udp_port_is_reported_once() -> void:
	var holder := PacketPeerUDP.new()
	check_eq(holder.bind(0, "127.0.0.1"), OK, "a UDP port is taken")
	var port := holder.get_local_port()
	var receiver := make_receiver(false)
	receiver.transport = AxisMocapReceiver.TRANSPORT_UDP
	receiver.port = port
	receiver.reconnect_interval = 0.02
	var errors := record_signal(receiver.error_occurred)
	add_child(receiver) # autostart
	check(not receiver.is_running(), "the receiver does not run on a busy port")
	# Long enough for many reconnect intervals, were it retrying.
	await wait_frames(30)
	check_eq(errors.size(), 1, "error_occurred once")
	if errors.size() > 0:
		check(String(errors[0][0]).contains(str(port)), "the message names the port: " + String(errors[0][0]))
	check(not receiver.is_running(), "still stopped")
	holder.close()


## A simulating receiver sending `packets`, in the tree, once it has emitted three Calc frames.
func _calc_receiver(packets: AxisMocapReceiver.SimulatorPackets) -> AxisMocapReceiver:
	var receiver := make_receiver()
	receiver.simulator_packets = packets
	receiver.emit_calc_frames = true
	var calc := record_signal(receiver.calc_frame_received)
	add_child(receiver)
	check(await wait_until(func(): return calc.size() >= 3, 5.0), "calc_frame_received from the simulator (%d)" % calc.size())
	return receiver


func test_simulated_calc_and_string_packets() -> void:
	var receiver := await _calc_receiver(AxisMocapReceiver.SIMULATOR_PACKETS_CALC)
	var frame := receiver.get_calc_frame(0)
	check(not frame.is_empty(), "get_calc_frame has data")
	if not frame.is_empty():
		var n: int = frame["bone_quat"].size()
		check(n > 0, "body parts in the calc frame (%d)" % n)
		for key in ["sensor_quat", "gyro", "accel", "velocity", "position", "lost"]:
			check_eq(frame[key].size(), n, key + " has one entry per body part")
		var q: Vector4 = frame["bone_quat"][0]
		check_near(q.length(), 1.0, 1e-3, "bone quaternions are unit length")
	check_eq(receiver.get_bone_transform(0, 0), Transform3D(), "no BVH pose from Calc packets")
	# Switching the packets while simulating restarts with string frames, which do carry a pose.
	receiver.simulator_packets = AxisMocapReceiver.SIMULATOR_PACKETS_BVH_STRING
	check(receiver.is_running(), "restarted")
	check(await wait_until(func(): return not receiver.get_bone_transform(0, 0).is_equal_approx(Transform3D()), 5.0),
			"string frames give a pose")


func test_simulated_bvh_and_calc_together() -> void:
	var receiver := await _calc_receiver(AxisMocapReceiver.SIMULATOR_PACKETS_BVH_AND_CALC)
	check(await wait_until(func(): return not receiver.get_bone_transform(0, 0).is_equal_approx(Transform3D()), 5.0),
			"and a BVH pose from the same receiver")
	var frame := receiver.get_calc_frame(0)
	check(not frame.is_empty(), "get_calc_frame has data")
	if not frame.is_empty():
		var lost := 0
		for flag in frame["lost"]:
			lost += int(flag)
		check_eq(lost, 42, "lost on the 42 parts without a suit sensor")
