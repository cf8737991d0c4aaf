# Long takes (issue 25): the built-in simulator sends 16 performers at 240 Hz, the main loop runs at
# 60 fps with a 150 ms stall of the main thread every 3 s (a shader compile, an import), and an
# AxisMocapRecorder records performer 0 onto a humanoid. Asserted: every stream frame of the take is
# recorded (0 dropped: frames count, not time), the take is saved, the file holds it. Printed: the
# recorded vs stream frames, get_dropped_frames(), the main thread's block in stop() and its longest
# frame until take_saved, the time until take_saved, RSS and the take's memory over time, the
# library's size.
#
# 20 s in CI. Benchmark mode: AXIS_SOAK_SECONDS=600 (and GODOT_TEST_TIMEOUT=900) for 10 minutes:
#   AXIS_SOAK_SECONDS=600 GODOT_TEST_TIMEOUT=900 tests/godot/run.sh long_take
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")
const STALL_MS := 150
const STALL_EVERY_S := 3.0

var receiver: AxisMocapReceiver
var modifier: AxisMocapModifier3D
var recorder: AxisMocapRecorder
var saved_max_fps := 0
var _stalling := false
var _next_stall_ms := 0
var _stalls := 0
var _longest_frame_ms := 0.0
var _last_frame_us := 0


func _enter_tree() -> void:
	saved_max_fps = Engine.max_fps


func _exit_tree() -> void:
	Engine.max_fps = saved_max_fps


## The test hook: a main-thread stall every few seconds while `_stalling`, and the longest frame.
func _process(_delta: float) -> void:
	var now := Time.get_ticks_usec()
	if _last_frame_us > 0:
		_longest_frame_ms = maxf(_longest_frame_ms, (now - _last_frame_us) / 1000.0)
	if _stalling and Time.get_ticks_msec() >= _next_stall_ms:
		OS.delay_msec(STALL_MS)
		_stalls += 1
		_next_stall_ms = Time.get_ticks_msec() + int(STALL_EVERY_S * 1000.0)
	_last_frame_us = Time.get_ticks_usec()


## Resident memory of this process in MB (Linux), or -1. Read line by line: /proc files report a
## length of 0, so FileAccess.get_file_as_string() reads nothing from them.
func rss_mb() -> float:
	var status := FileAccess.open("/proc/self/status", FileAccess.READ)
	while status != null and not status.eof_reached():
		var line := status.get_line()
		if line.begins_with("VmRSS:"):
			return float(line.split(":")[1].strip_edges().split(" ")[0]) / 1024.0
	return -1.0


func test_long_take_keeps_every_frame_through_stalls_and_stops_at_once() -> void:
	var seconds := float(OS.get_environment("AXIS_SOAK_SECONDS")) if OS.has_environment("AXIS_SOAK_SECONDS") else 20.0
	var sample_every := 30.0 if seconds >= 120.0 else 2.0
	Engine.max_fps = 60
	var path := "user://soak_takes.res"
	if FileAccess.file_exists(path):
		DirAccess.remove_absolute(path)
	receiver = AxisMocapReceiver.new()
	receiver.simulate = true
	receiver.simulator_avatars = 16
	receiver.simulator_rate = 240
	add_child(receiver)
	var rig := Node3D.new()
	rig.name = "Rig"
	add_child(rig)
	var skeleton := Rigs.rotated_humanoid_rig()
	rig.add_child(skeleton)
	var player := AnimationPlayer.new()
	rig.add_child(player)
	recorder = add_recorded_rig(skeleton, receiver, player, path)
	modifier = recorder.get_node(recorder.modifier) as AxisMocapModifier3D
	if not check(await wait_until(func() -> bool: return modifier.has_pose(), 10.0), "the modifier drives the rig"):
		return
	var saved := record_signal(recorder.take_saved)
	var failed := record_signal(recorder.take_save_failed)
	var stopped := record_signal(recorder.recording_stopped)
	var rss_start := rss_mb()
	check(recorder.start("soak"), "start()")
	_stalling = true
	_next_stall_ms = Time.get_ticks_msec() + int(STALL_EVERY_S * 1000.0)
	var start_ms := Time.get_ticks_msec()
	var next_sample := 0.0
	var rss_peak := rss_start
	var samples := PackedStringArray()
	while true:
		var elapsed := (Time.get_ticks_msec() - start_ms) / 1000.0
		if elapsed >= next_sample:
			var rss := rss_mb()
			rss_peak = maxf(rss_peak, rss)
			samples.append("t=%5.0f s  RSS %7.1f MB  take %6.2f MB  frames %d" % [elapsed, rss, recorder.get_take_memory() / 1048576.0, recorder.get_recorded_frames()])
			next_sample += sample_every
		if elapsed >= seconds:
			break
		await get_tree().process_frame
	_stalling = false
	var first_index := -1
	var avatars := receiver.get_avatars()
	receiver.stop() # freezes the stream: every frame it sent is queued for the recorder now
	var last_index: int = receiver.get_avatars()[0]["last_frame_index"] if not avatars.is_empty() else -1
	var usec := Time.get_ticks_usec()
	check(recorder.stop(), "stop()")
	var stop_ms := (Time.get_ticks_usec() - usec) / 1000.0
	var frames := recorder.get_recorded_frames()
	var dropped := recorder.get_dropped_frames()
	_longest_frame_ms = 0.0
	_last_frame_us = Time.get_ticks_usec()
	var saving_start := Time.get_ticks_usec()
	var progress := PackedStringArray()
	while saved.is_empty() and failed.is_empty() and (Time.get_ticks_usec() - saving_start) < 120 * 1000000:
		progress.append("%.0f%%" % (recorder.get_finalize_progress() * 100.0))
		var rss := rss_mb()
		rss_peak = maxf(rss_peak, rss)
		await get_tree().process_frame
	var saved_ms := (Time.get_ticks_usec() - saving_start) / 1000.0
	var longest_while_saving := _longest_frame_ms
	check(failed.is_empty(), "no take_save_failed: %s" % [failed])
	if not check_eq(saved.size(), 1, "take_saved once"):
		return
	check_eq(stopped.size(), 1, "recording_stopped once")
	var animation: Animation = stopped[0][1] if stopped.size() == 1 else null
	if not check(animation != null, "the take's Animation"):
		return
	first_index = animation.get_meta("axis_first_frame_index", -1)
	var stream_frames := last_index - first_index + 1
	var size_mb := FileAccess.open(path, FileAccess.READ).get_length() / 1048576.0
	print("long take: %.0f s, 16 performers x 240 Hz, main loop 60 fps, %d main-thread stalls of %d ms" % [seconds, _stalls, STALL_MS])
	print("  recorded frames %d of %d stream frames (%d..%d); get_dropped_frames() %d" % [frames, stream_frames, first_index, last_index, dropped])
	print("  stop() blocked the main thread %.2f ms; take_saved after %.0f ms; longest frame meanwhile %.1f ms" % [stop_ms, saved_ms, longest_while_saving])
	print("  saved library %.2f MB (%d tracks, %.1f s); RSS start %.1f MB, peak %.1f MB (peak - start %.1f MB)" % [size_mb, animation.get_track_count(), animation.length, rss_start, rss_peak, rss_peak - rss_start])
	print("  progress seen while saving: %s" % ", ".join(progress.slice(0, mini(progress.size(), 12))))
	for line in samples:
		print("  " + line)
	# The assertions: frames, not time.
	check_eq(dropped, 0, "no frame dropped through %d stalls of %d ms" % [_stalls, STALL_MS])
	check_eq(frames, stream_frames, "every stream frame of the take is recorded")
	check(_stalls >= 3, "the stalls happened (%d)" % _stalls)
	# Memory, not time: the take's growth stays within 4x the saved file plus 32 MB (issue 25).
	if rss_start > 0.0:
		check(rss_peak - rss_start <= 4.0 * size_mb + 32.0,
				"peak memory %.1f MB above the start is within 4 x %.2f MB + 32 MB" % [rss_peak - rss_start, size_mb])
	var loaded := ResourceLoader.load(path, "AnimationLibrary", ResourceLoader.CACHE_MODE_IGNORE) as AnimationLibrary
	check(loaded != null and loaded.has_animation("soak"), "the file holds the take")
	if loaded != null and loaded.has_animation("soak"):
		check_near(loaded.get_animation("soak").length, animation.length, 1e-3, "the saved take is the whole take")
	DirAccess.remove_absolute(path)
