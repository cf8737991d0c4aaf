# The lossless Calc path in Godot: AxisMocapReceiver's Calc taps (AxisMocapCalcTap handles), read by
# a main loop slower than the stream (Engine.max_fps = 12 against 60 and 120 Hz, as a slow editor
# redraw), through the panel's export code (editor/calc_stream.gd: taps into AxisMocapCalcCsv and the
# plot's sampler) and take_frames(); and the handle's life: freed, closed twice, outliving its
# receiver, across a restart.
# The newest-value path (get_calc_frame once per frame, what the panel exported before) runs beside
# it for comparison and is printed, not asserted.
extends "res://test_case.gd"

const CalcStream := preload("res://addons/axis_mocap/editor/calc_stream.gd")
const CalcSampler := preload("res://addons/axis_mocap/editor/calc_sampler.gd")
const LOOP_FPS := 12
const CLI_CSV := "user://test_calc_tap_cli.csv"  # `axis-mocap csv` of the stream
const OURS_CSV := "user://test_calc_tap_godot.csv"  # the panel's export of the same stream


## A receiver on its own simulator, not started.
func _simulator(rate: int, packets: AxisMocapReceiver.SimulatorPackets, avatars := 1) -> AxisMocapReceiver:
	var receiver := AxisMocapReceiver.new()
	receiver.autostart = false
	receiver.simulate = true
	receiver.simulator_rate = rate
	receiver.simulator_avatars = avatars
	receiver.simulator_packets = packets
	add_child(receiver)
	return receiver


func _rows(path: String) -> PackedStringArray:
	return FileAccess.get_file_as_string(path).strip_edges().split("\n")


## Frame indices (column 4) of a CSV's rows that are not one more than the row before.
func _gaps(rows: PackedStringArray) -> int:
	var gaps := 0
	for i in range(2, rows.size()):
		gaps += 1 if int(rows[i].split(",")[3]) != int(rows[i - 1].split(",")[3]) + 1 else 0
	return gaps


## `axis-mocap serve` streams BVH and Calc at 60 Hz to two TCP clients at once: a live
## `axis-mocap csv` (every frame, the CLI's way) and an AxisMocapReceiver read at 12 fps. The
## panel's export must have the CLI's rows, one per Calc frame, cell for cell but the timestamp.
func test_export_at_12_fps_has_every_frame_of_a_60_hz_stream() -> void:
	var cli_path := require_cli()
	if cli_path.is_empty():
		return
	var port := 48200 + randi() % 500
	var server := OS.create_process(
		cli_path,
		PackedStringArray(
			["serve", "--tcp", str(port), "--kind", "bvh+calc", "--rate", "60", "--frames", "480", "--wait-clients", "2"]
		)
	)
	if not check(server > 0, "axis-mocap serve started"):
		return
	var receiver := AxisMocapReceiver.new()
	receiver.autostart = false
	receiver.port = port
	receiver.reconnect_interval = 0.05
	add_child(receiver)
	var export := CalcStream.new()
	export.follow(receiver, 0)
	var sampler := CalcSampler.new()  # the plot's, fed as the panel feeds it
	var plotted := 0
	var newest_only := AxisMocapCalcCsv.new()  # the old panel path, for the printed comparison
	receiver.start()
	# Both clients retry until the server listens; it holds the stream until both are connected.
	var client := OS.create_process(cli_path, PackedStringArray(["csv", "127.0.0.1:%d" % port, "--kind", "calc", "-o", ProjectSettings.globalize_path(CLI_CSV)]))
	if not check(client > 0, "axis-mocap csv started"):
		OS.kill(server)
		return
	set_main_loop_fps(LOOP_FPS)
	var loops := 0
	var deadline := Time.get_ticks_msec() + 30000
	# Until the server has sent everything and closed (both clients see the end).
	while (OS.is_process_running(server) or OS.is_process_running(client)) and Time.get_ticks_msec() < deadline:
		for frame in export.pump():
			plotted += 1 if sampler.sample_frame(frame, frame["time"]) else 0
		newest_only.capture(receiver.get_calc_frame(0), loops / float(LOOP_FPS))
		loops += 1
		await get_tree().process_frame
	set_main_loop_fps(0)  # as fast as it goes: the test's remaining waits are short
	await get_tree().process_frame
	for frame in export.pump():
		plotted += 1 if sampler.sample_frame(frame, frame["time"]) else 0
	var avatar: Dictionary = receiver.get_avatars()[0] if not receiver.get_avatars().is_empty() else {}
	receiver.stop()
	if OS.is_process_running(server) or OS.is_process_running(client):
		OS.kill(server)
		OS.kill(client)
		check(false, "the stream did not end in 30 s")
		return
	check_eq(export.write(ProjectSettings.globalize_path(OURS_CSV), AxisMocapReceiver.SKELETON_AXIS_STUDIO, String(avatar.get("name", ""))), OK, "written")
	var ours := _rows(OURS_CSV)
	var theirs := _rows(CLI_CSV)
	# With BVH + Calc the receiver counts both kinds: half of its frames are Calc frames.
	var calc_frames := int(avatar.get("frames", 0)) / 2
	print(
		(
			"  60 Hz BVH+Calc read at %d fps (%d main-loop frames): %d Calc frames received, CLI csv %d rows, export through the Calc tap %d rows (newest-value path: %d), tap overflows %d, plotted %d"
			% [LOOP_FPS, loops, calc_frames, theirs.size() - 1, ours.size() - 1, newest_only.get_frame_count(), export.lost(), plotted]
		)
	)
	check(loops < calc_frames / 2, "the main loop ran slower than the stream (%d loops, %d frames)" % [loops, calc_frames])
	check_eq(ours.size() - 1, calc_frames, "one row per Calc frame the receiver counted")
	check_eq(ours.size(), theirs.size(), "as many rows as the CLI's csv of the same stream")
	check_eq(_gaps(ours), 0, "no gap in frame_index")
	check_eq(export.lost(), 0, "the tap lost nothing")
	check_eq(plotted, calc_frames, "the plot got every frame too")
	check_eq(sampler.buffer.stored_count(), calc_frames, "and keeps them (under 10 s of stream)")
	check_eq(ours[0], theirs[0], "the same header")
	var same := 0
	for i in range(1, mini(ours.size(), theirs.size())):
		same += 1 if ours[i].split(",").slice(1) == theirs[i].split(",").slice(1) else 0
	check_eq(same, ours.size() - 1, "every row equals the CLI's row, in the same order (but the timestamp)")
	for f in [CLI_CSV, OURS_CSV]:
		DirAccess.remove_absolute(ProjectSettings.globalize_path(f))


## The receiver's own simulator at 120 Hz, Calc only, read with take_frames() at 12 fps: every
## frame once, in order, each a Dictionary like get_calc_frame()'s with avatar, sequence and time.
func test_take_frames_at_12_fps_has_every_frame_of_a_120_hz_stream() -> void:
	var receiver := _simulator(120, AxisMocapReceiver.SIMULATOR_PACKETS_CALC, 2)
	var tap := receiver.open_calc_tap(1)
	if not check(tap != null and tap.is_open(), "an open tap"):
		return
	check_eq(tap.get_avatar(), 1, "on the avatar asked for")
	receiver.start()
	set_main_loop_fps(LOOP_FPS)
	var frames: Array[Dictionary] = []
	var loops := 0
	var deadline := Time.get_ticks_msec() + 20000
	while frames.size() < 360 and Time.get_ticks_msec() < deadline:
		frames.append_array(tap.take_frames())
		loops += 1
		await get_tree().process_frame
	set_main_loop_fps(0)  # as fast as it goes: the test's remaining waits are short
	receiver.stop()
	frames.append_array(tap.take_frames())
	var counted := 0
	for a: Dictionary in receiver.get_avatars():
		if int(a["index"]) == 1:
			counted = int(a["frames"])
	print("  120 Hz Calc read at %d fps (%d loops): %d frames received for avatar 1, %d taken" % [LOOP_FPS, loops, counted, frames.size()])
	if not check(frames.size() >= 360, "360 frames taken, got %d" % frames.size()):
		return
	check(loops < frames.size() / 4, "several frames per main-loop frame (%d loops)" % loops)
	check_eq(frames.size(), counted, "every frame the receiver counted")
	check_eq(tap.get_overflows(), 0, "no overflow")
	var in_order := true
	for i in range(1, frames.size()):
		in_order = (
			in_order
			and int(frames[i]["frame_index"]) == int(frames[i - 1]["frame_index"]) + 1
			and int(frames[i]["sequence"]) > int(frames[i - 1]["sequence"])
			and float(frames[i]["time"]) >= float(frames[i - 1]["time"])
		)
	check(in_order, "consecutive frame indices, increasing sequence and time")
	var f := frames[0]
	check_eq(int(f["avatar"]), 1, "the tapped avatar")
	var keys := receiver.get_calc_frame(1).keys()
	for k in keys:
		check(f.has(k), "has get_calc_frame()'s key %s" % k)
	check((f["accel"] as PackedVector3Array).size() > 0, "per-part arrays")
	check(tap.take_frames().is_empty(), "nothing twice")
	check_eq(tap.get_pending(), 0, "nothing pending")
	tap.close()


## A tap nobody reads overflows: its oldest frames are lost, counted and reported.
func test_unread_tap_counts_and_reports_overflows() -> void:
	var receiver := _simulator(240, AxisMocapReceiver.SIMULATOR_PACKETS_BVH_AND_CALC)
	var errors := record_signal(receiver.error_occurred)
	var tap := receiver.open_calc_tap(0, 8)
	receiver.start()
	check(await wait_until(func() -> bool: return tap.get_overflows() > 0, 10.0), "overflowed")
	check(await wait_until(func() -> bool: return not errors.is_empty(), 5.0), "error_occurred reported it")
	if not errors.is_empty():
		check(String(errors[0][0]).contains("lost"), "the message says frames were lost: %s" % errors[0][0])
	var frames := tap.take_frames()
	check_eq(frames.size(), 8, "the ring's capacity, the newest frames")
	receiver.stop()
	check(receiver.open_calc_tap(-1) == null, "a negative avatar is refused")
	check(receiver.open_calc_tap(0, 0) == null, "so is a ring of no frame")


func _open_taps(receiver: AxisMocapReceiver) -> int:
	return int(receiver.get_stats()["calc_taps"])


func _queued(receiver: AxisMocapReceiver) -> int:
	return int(receiver.get_stats()["calc_tap_frames"])


func _frames(receiver: AxisMocapReceiver, avatar: int) -> int:
	for a: Dictionary in receiver.get_avatars():
		if int(a["index"]) == avatar:
			return int(a["frames"])
	return 0


## Dropping the last reference to a handle closes its tap: the receiver counts one tap less and
## queues no more frames for it, while the stream goes on and the other tap still gets every frame.
func test_freeing_the_handle_closes_its_tap() -> void:
	var receiver := _simulator(240, AxisMocapReceiver.SIMULATOR_PACKETS_CALC)
	var kept := receiver.open_calc_tap(0)
	var dropped := receiver.open_calc_tap(0)
	check_eq(_open_taps(receiver), 2, "two taps open")
	receiver.start()
	# The lambdas capture the receiver only: one capturing a handle would keep it alive.
	check(await wait_until(func() -> bool: return _frames(receiver, 0) >= 20, 10.0), "frames flow")
	var both := dropped.take_frames().size()
	check(both >= 20, "into both taps (%d)" % both)
	check_eq(kept.take_frames().size(), both, "each tap gets every frame")
	dropped = null  # the last reference: the handle is freed here
	check_eq(_open_taps(receiver), 1, "freeing the handle closed its tap")
	var queued := _queued(receiver)
	var received := _frames(receiver, 0)
	check(await wait_until(func() -> bool: return _frames(receiver, 0) >= received + 40, 10.0), "the stream goes on")
	var taken := kept.take_frames().size()
	check(taken >= 40, "the open tap still gets them (%d)" % taken)
	check_eq(_queued(receiver) - queued, taken, "frames are queued for the open tap only")
	kept = null
	check_eq(_open_taps(receiver), 0, "no tap left")
	queued = _queued(receiver)
	received = _frames(receiver, 0)
	check(await wait_until(func() -> bool: return _frames(receiver, 0) >= received + 40, 10.0), "the stream goes on")
	check_eq(_queued(receiver), queued, "no frame is queued for anybody")
	receiver.stop()


## close() ends the tap at once; a second close(), or the freeing after it, changes nothing, not even
## a tap opened since under the same core id.
func test_closing_twice_is_harmless() -> void:
	var receiver := _simulator(240, AxisMocapReceiver.SIMULATOR_PACKETS_CALC)
	var first := receiver.open_calc_tap(0)
	first.close()
	check(not first.is_open(), "closed")
	check_eq(_open_taps(receiver), 0, "the receiver closed it")
	var second := receiver.open_calc_tap(0)  # may reuse the first one's core id
	first.close()
	first = null
	check(second.is_open(), "another handle's tap stays open")
	check_eq(_open_taps(receiver), 1, "one tap open")
	receiver.start()
	check(await wait_until(func() -> bool: return second.get_pending() > 0, 10.0), "and gets frames")
	receiver.stop()
	var closed := receiver.open_calc_tap(0)
	closed.close()
	check(closed.take_frames().is_empty(), "a closed tap has no frame")
	check_eq(closed.get_pending(), 0, "nothing pending")
	check_eq(closed.get_overflows(), 0, "nothing lost")
	var made := AxisMocapCalcTap.new()  # not from a receiver: a closed handle
	check(not made.is_open(), "a handle made with new() is closed")
	made.close()
	check(made.take_frames().is_empty(), "and reads nothing")


## A handle kept after its receiver was freed is closed, reads nothing, and can be closed and
## dropped without touching the freed receiver.
func test_handle_outliving_its_receiver() -> void:
	var receiver := _simulator(240, AxisMocapReceiver.SIMULATOR_PACKETS_CALC)
	var tap := receiver.open_calc_tap(0)
	receiver.start()
	check(await wait_until(func() -> bool: return tap.get_pending() > 0, 10.0), "frames flow")
	receiver.free()
	check(not tap.is_open(), "not open once the receiver is gone")
	check(tap.take_frames().is_empty(), "no frame")
	check_eq(tap.get_pending(), 0, "nothing pending")
	check_eq(tap.get_overflows(), 0, "nothing lost")
	check_eq(tap.get_avatar(), 0, "still says which avatar it was on")
	check_eq(AxisMocapCalcCsv.new().capture_calc_tap(tap), 0, "a CSV takes nothing from it")
	tap.close()
	tap.close()
	tap = null  # its destructor closes nothing: the receiver's taps went with it


## A restart (stop(), start(), or a setting that restarts) keeps the tap open; the frames of the
## stopped session it still held are dropped at the next start, and the new session's flow in.
func test_tap_stays_open_across_a_restart() -> void:
	var receiver := _simulator(240, AxisMocapReceiver.SIMULATOR_PACKETS_CALC)
	var tap := receiver.open_calc_tap(0)
	receiver.start()
	check(await wait_until(func() -> bool: return tap.get_pending() >= 60, 10.0), "frames flow")
	receiver.stop()
	var held := tap.get_pending()
	await wait_frames(3)
	check_eq(tap.get_pending(), held, "a stopped receiver queues nothing, the frames stay until the next start")
	check(tap.is_open(), "open while stopped")
	receiver.start()
	var left := tap.get_pending()
	check(left < held, "the stopped session's frames are dropped at start (%d of %d left)" % [left, held])
	check(tap.is_open(), "open after the restart")
	check(await wait_until(func() -> bool: return tap.get_pending() >= 20, 10.0), "the new session's frames flow in")
	receiver.simulator_rate = 120  # a setting that restarts the running simulator
	check(receiver.is_running(), "restarted")
	check(tap.is_open(), "open after that restart too")
	check(await wait_until(func() -> bool: return tap.get_pending() >= 20, 10.0), "and gets frames")
	check_eq(_open_taps(receiver), 1, "one tap, never reopened")
	receiver.stop()
