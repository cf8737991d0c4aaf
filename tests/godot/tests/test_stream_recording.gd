# AxisMocapRecorder at stream rate: every stream frame becomes a key, whatever the render rate;
# keys hold the stream's poses; frames missing from the stream stay missing (a step, no blend).
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")

var receiver: AxisMocapReceiver
var skeleton: Skeleton3D
var modifier: AxisMocapModifier3D
var recorder: AxisMocapRecorder
var saved_max_fps := 0
var stopped_takes: Array[Animation] = []


func _enter_tree() -> void:
	saved_max_fps = Engine.max_fps


func _exit_tree() -> void:
	Engine.max_fps = saved_max_fps


func setup_scene(rx: AxisMocapReceiver) -> void:
	receiver = rx
	add_child(receiver)
	skeleton = Rigs.axis_rig()
	add_child(skeleton)
	recorder = add_recorded_rig(skeleton, receiver, null, "") # "": keep the take in memory
	modifier = recorder.get_node(recorder.modifier) as AxisMocapModifier3D
	recorder.rotation_tolerance_deg = 0.0 # every stream frame stays a key
	recorder.position_tolerance_m = 0.0
	recorder.recording_stopped.connect(func(_n: String, a: Animation) -> void: stopped_takes.append(a))


func simulated(rate: int) -> AxisMocapReceiver:
	var rx := AxisMocapReceiver.new()
	rx.simulate = true
	rx.simulator_rate = rate
	return rx


func hips_track(animation: Animation) -> int:
	for i in animation.get_track_count():
		if String(animation.track_get_path(i)).ends_with(":Hips") and animation.track_get_type(i) == Animation.TYPE_ROTATION_3D:
			return i
	return -1


## Records `seconds` of a `rate` Hz simulator stream with the main loop capped at `fps`; returns
## the keys per second of the take and checks one key per stream frame.
func record_at(rate: int, fps: int, seconds: float) -> float:
	Engine.max_fps = fps
	setup_scene(simulated(rate))
	if not check(await wait_until(func(): return modifier.has_pose(), 10.0), "the modifier drives the rig"):
		return 0.0
	var first_index: int = receiver.get_avatars()[0]["last_frame_index"]
	check(recorder.start("rate_%d_at_%d" % [rate, fps]), "start()")
	var render_frames := 0
	var start_ms := Time.get_ticks_msec()
	while Time.get_ticks_msec() - start_ms < int(seconds * 1000.0):
		await get_tree().process_frame
		render_frames += 1
	receiver.stop() # freezes the stream: every frame it sent is in the queue now
	var last_index: int = receiver.get_avatars()[0]["last_frame_index"]
	check(recorder.stop(), "stop()")
	var frames := recorder.get_recorded_frames()
	check(frames > 0, "get_recorded_frames() right after stop() is the take's count, got %d" % frames)
	await wait_until(func() -> bool: return recorder.get_finalizing_takes().is_empty(), 30.0)
	var animation: Animation = stopped_takes.back() if not stopped_takes.is_empty() else null
	if not check(animation != null, "recording_stopped hands over the take"):
		return 0.0
	var take_first: int = animation.get_meta("axis_first_frame_index", -1)
	check(take_first >= first_index, "the take starts at or after start(): %d >= %d" % [take_first, first_index])
	# One key per stream frame, from the first frame of the take to the last one sent.
	var stream_frames := last_index - take_first + 1
	check_eq(frames, stream_frames, "recorded frames = stream frames %d..%d" % [take_first, last_index])
	check_eq(recorder.get_dropped_frames(), 0, "no frame lost")
	var track := hips_track(animation)
	if check(track >= 0, "Hips rotation track"):
		check_eq(animation.track_get_key_count(track), frames, "one Hips key per stream frame")
		# Keys sit at stream time: spaced by the stream period, not the render period.
		var span := animation.track_get_key_time(track, animation.track_get_key_count(track) - 1) - animation.track_get_key_time(track, 0)
		check_near(span / maxi(1, frames - 1), 1.0 / rate, 0.25 / rate, "mean key spacing")
	var keys_per_second: float = frames / maxf(animation.length, 1e-6)
	print("  %d Hz stream at max_fps %d: %d render frames, %d stream frames, %d keys, %.1f keys/s" %
			[rate, fps, render_frames, stream_frames, frames, keys_per_second])
	check(frames > render_frames * (float(rate) / fps) * 0.6, "far more keys than render frames (%d vs %d)" % [frames, render_frames])
	return keys_per_second


func test_120_hz_stream_at_30_fps_keeps_every_frame() -> void:
	var kps := await record_at(120, 30, 2.0)
	check_near(kps, 120.0, 12.0, "keys per second")


func test_240_hz_stream_at_60_fps_keeps_every_frame() -> void:
	var kps := await record_at(240, 60, 2.0)
	check_near(kps, 240.0, 24.0, "keys per second")


## A binary BVH frame (header generation B, Axis Studio 1.1.0.1, no displacement, no reference):
## the Hips turned `yaw` degrees about Y, everything else at rest.
func bvh_packet(frame_index: int, yaw: float, timecode: int) -> PackedByteArray:
	var b := StreamPeerBuffer.new()
	b.big_endian = false
	b.put_u16(0xDDFF)
	for v in [1, 0, 1, 1]: # version build, revision, minor, major
		b.put_u8(v)
	b.put_u16(180)
	b.put_u8(0) # with_disp
	b.put_u8(0) # with_ref
	b.put_u32(0) # avatar_index
	var name := "chr00".to_utf8_buffer()
	name.resize(32)
	b.put_data(name)
	b.put_u32(frame_index)
	b.put_u32(1)
	b.put_u32(timecode)
	b.put_u32(0)
	b.put_u16(0xEEFF)
	for v in [0.0, 91.43, 0.0, yaw, 0.0, 0.0]: # Hips position (cm), rotation Y X Z (degrees)
		b.put_float(v)
	for i in 58 * 3:
		b.put_float(0.0)
	return b.data_array


func test_dropped_frames_stay_gaps_and_keys_match_the_stream() -> void:
	var rx := AxisMocapReceiver.new()
	rx.transport = AxisMocapReceiver.TRANSPORT_UDP
	rx.host = "127.0.0.1"
	rx.port = 0
	setup_scene(rx)
	var port: int = receiver.get_stats()["bound_port"]
	check(port > 0, "UDP bound")
	var udp := PacketPeerUDP.new()
	udp.set_dest_address("127.0.0.1", port)
	# 01:02:03 frame 4 (rate code 0): what Axis Studio puts into a frame with timecode.
	var timecode := 4 | (3 << 10) | (2 << 16) | (1 << 22)
	udp.put_packet(bvh_packet(1000, 0.0, timecode))
	if not check(await wait_until(func(): return modifier.has_pose(), 5.0), "the modifier drives the rig"):
		return
	check(recorder.start("gaps"), "start()")
	# Frames 1001..1060 at one per render frame, without 1021..1025 and 1041..1043.
	var sent := []
	for i in range(1001, 1061):
		if (i >= 1021 and i <= 1025) or (i >= 1041 and i <= 1043):
			continue
		udp.put_packet(bvh_packet(i, float(i - 1000), timecode + (i - 1000)))
		sent.append(i)
		await get_tree().process_frame
	await wait_until(func(): return receiver.get_avatars()[0]["last_frame_index"] == 1060, 5.0)
	var animation := await stop_take(recorder)
	check_eq(recorder.get_recorded_frames(), sent.size(), "every frame that arrived is a key")
	check_eq(recorder.get_dropped_frames(), 8, "5 + 3 frames missing")
	if not check(animation != null, "stop() returns the take"):
		return
	check_eq(animation.get_meta("axis_dropped_frames", -1), 8, "dropped frames in the metadata")
	var tc: Dictionary = animation.get_meta("axis_timecode", {})
	check_eq(tc.get("hour", -1), 1, "timecode hour of the first frame")
	check_eq(tc.get("second", -1), 3, "timecode second")
	check_eq(tc.get("frame", -1), 4 + (sent[0] - 1000), "timecode frame of the first recorded frame")
	var track := hips_track(animation)
	if not check(track >= 0, "Hips rotation track"):
		return
	# Each stream frame is one key holding that frame's pose, plus one hold key per gap.
	check_eq(animation.track_get_key_count(track), sent.size() + 2, "keys = frames + 2 hold keys")
	var k := 0
	var frame_keys := []
	for i in animation.track_get_key_count(track):
		var q: Quaternion = animation.track_get_key_value(track, i)
		frame_keys.append([animation.track_get_key_time(track, i), rad_to_deg(q.get_angle())])
	# Drop the hold keys (they repeat the value before them).
	var values := []
	var times := []
	for i in frame_keys.size():
		if i > 0 and absf(frame_keys[i][1] - frame_keys[i - 1][1]) < 1e-4:
			continue
		times.append(frame_keys[i][0])
		values.append(frame_keys[i][1])
	check_eq(values.size(), sent.size(), "distinct keys")
	for i in mini(values.size(), sent.size()):
		if not check_near(values[i], float(sent[i] - 1000), 0.01, "key %d holds frame %d's Hips yaw" % [i, sent[i]]):
			break
	# Across a gap the pose steps: half-way through it, the take still shows the frame before it.
	var before := sent.find(1020)
	var after := sent.find(1026)
	if before >= 0 and after >= 0 and after < times.size():
		var mid: float = (times[before] + times[after]) * 0.5
		var q_mid: Quaternion = animation.rotation_track_interpolate(track, mid)
		check_near(rad_to_deg(q_mid.get_angle()), 20.0, 0.01, "mid-gap pose is frame 1020's, not a blend")


func bvh_frames(path: String) -> int:
	for line in FileAccess.get_file_as_string(path).split("\n"):
		if line.begins_with("Frames:"):
			return int(line.get_slice(":", 1))
	return -1


func test_takes_export_as_bvh_on_the_performer_or_the_rig() -> void:
	setup_scene(simulated(120))
	if not check(await wait_until(func(): return modifier.has_pose(), 10.0), "the modifier drives the rig"):
		return
	recorder.library_path = "user://bvh_export_takes.res"
	recorder.export_bvh = true
	for on_rig in [false, true]:
		recorder.bvh_on_rig = on_rig
		var saved := record_signal(recorder.take_saved)
		check(recorder.start("bvh_take"), "start()")
		await wait_until(func(): return recorder.get_recorded_frames() >= 30, 5.0)
		await stop_take(recorder)
		var path := recorder.get_last_bvh_path()
		check(path.ends_with(".bvh") and FileAccess.file_exists(path), "BVH written next to the library: %s" % path)
		check(saved.any(func(args): return args[0] == path), "take_saved with the BVH path")
		var text := FileAccess.get_file_as_string(path)
		check(text.begins_with("HIERARCHY\nROOT Hips"), "a BVH rooted at Hips")
		check(text.contains("JOINT Neck1"), "the joints of the Axis-named rig / skeleton")
		# The performer's BVH gives every joint 6 channels; the rig's only its root and Hips.
		check_eq(text.contains("CHANNELS 3"), on_rig, "3-channel joints only on the rig (rig: %s)" % on_rig)
		check_eq(bvh_frames(path), recorder.get_recorded_frames(), "one BVH frame per recorded stream frame (rig: %s)" % on_rig)
		DirAccess.remove_absolute(path)
	DirAccess.remove_absolute("user://bvh_export_takes.res")


## (frame count, the Hips Yrotation of every row) of a BVH file; the Hips channels come first.
func bvh_hips_yaw(path: String, yaw_column: int) -> Array:
	var lines := FileAccess.get_file_as_string(path).split("\n")
	var at := lines.find("MOTION")
	var count := lines[at + 1].get_slice(":", 1).strip_edges().to_int()
	var yaw := []
	for i in range(at + 3, lines.size()):
		if lines[i].strip_edges().is_empty():
			continue
		yaw.append(lines[i].split(" ", false)[yaw_column].to_float())
	return [count, yaw]


## Issue 20: the BVH export follows the rules of `axis-mocap bvh`, through the same core exporter.
## Frames that arrive in one TCP read (one receive time) are each a frame, in frame_index order; a
## frame_index reset continues the file as a new segment; a NaN is held from the last finite value.
func test_frames_of_one_read_a_reset_and_a_nan_export_like_the_cli() -> void:
	var server := TCPServer.new()
	check_eq(server.listen(0, "127.0.0.1"), OK, "a loopback TCP server")
	var rx := AxisMocapReceiver.new()
	rx.transport = AxisMocapReceiver.TRANSPORT_TCP
	rx.host = "127.0.0.1"
	rx.port = server.get_local_port()
	setup_scene(rx)
	recorder.library_path = "user://recorder_bvh_rules.res"
	recorder.export_bvh = true
	if not check(await wait_until(func(): return server.is_connection_available(), 5.0), "the receiver connects"):
		return
	var peer := server.take_connection()
	peer.put_data(bvh_packet(999, -1.0, 0))
	if not check(await wait_until(func(): return modifier.has_pose(), 5.0), "the modifier drives the rig"):
		return
	# Session 1: frames 1000..1099, four to a write (the receiver reads them together, one receive
	# time); session 2 after a restart: frames 0..39, frame 20's yaw NaN.
	var sent := []
	for i in 100:
		sent.append([1000 + i, float(i)])
	for i in 40:
		sent.append([i, NAN if i == 20 else float(100 + i)])
	for on_rig in [false, true]:
		recorder.bvh_on_rig = on_rig
		check(recorder.start("bvh_rules"), "start()")
		for k in range(0, sent.size(), 4):
			var batch := PackedByteArray()
			for j in range(k, mini(k + 4, sent.size())):
				batch.append_array(bvh_packet(sent[j][0], sent[j][1], 0))
			peer.put_data(batch)
			await get_tree().process_frame
		var last: int = sent[-1][0]
		await wait_until(func(): return receiver.get_avatars()[0]["last_frame_index"] == last, 5.0)
		await wait_frames(3)
		await stop_take(recorder) # the take and its BVH are written off the main thread
		check_eq(recorder.get_recorded_frames(), sent.size(), "every frame recorded (rig: %s)" % on_rig)
		var path := recorder.get_last_bvh_path()
		if not check(FileAccess.file_exists(path), "BVH written: %s" % path):
			return
		check(not FileAccess.get_file_as_string(path).to_lower().contains("nan"), "no nan in the file")
		# Hips: 6 channels, Y rotation after the 3 positions.
		var got: Array = bvh_hips_yaw(path, 3)
		check_eq(got[0], sent.size(), "one BVH frame per stream frame (rig: %s)" % on_rig)
		var yaw: Array = got[1]
		if on_rig:
			# The rig's Hips rotation is local to its rest: every stream frame still its own row.
			var distinct := 0
			for i in range(1, yaw.size()):
				distinct += 1 if absf(yaw[i] - yaw[i - 1]) > 1e-4 else 0
			check(distinct >= sent.size() - 3, "rows change frame by frame on the rig (%d)" % distinct)
			yaw = []
		for i in mini(yaw.size(), sent.size()):
			var expected: float = sent[i][1] if not is_nan(sent[i][1]) else sent[i - 1][1]
			if not check_near(yaw[i], expected, 0.01, "row %d holds frame %d's yaw (rig: %s)" % [i, sent[i][0], on_rig]):
				break
		DirAccess.remove_absolute(path)
		# The next pass starts a fresh session after the same reset.
		peer.put_data(bvh_packet(999, -1.0, 0))
		await wait_until(func(): return receiver.get_avatars()[0]["last_frame_index"] == 999, 5.0)
	DirAccess.remove_absolute("user://recorder_bvh_rules.res")
	peer.disconnect_from_host()
	server.stop()
