# AxisMocapReceiver's remote control of Axis Studio against the in-process simulator: the
# command methods, command_replied, calibration_progress and axis_recording_changed.
extends "res://test_case.gd"


func make_receiver() -> AxisMocapReceiver:
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	receiver.simulator_rate = 60
	return receiver


## Every command_replied emission as [id, command, stage, code, message].
func record_replies(receiver: AxisMocapReceiver) -> Array:
	var calls: Array = []
	receiver.command_replied.connect(func(id: int, command: String, stage: String, code: int, message: String):
		calls.append([id, command, stage, code, message]))
	return calls


func final_reply(replies: Array, id: int) -> Array:
	for r in replies:
		if r[0] == id and r[2] in ["result", "no_reply", "send_failed"]:
			return r
	return []


func test_zero_position_replies_and_brings_the_hips_to_the_origin() -> void:
	var receiver := make_receiver()
	var replies := record_replies(receiver)
	add_child(receiver)
	check(await wait_until(func(): return receiver.get_avatars().size() > 0), "an avatar appeared")
	# The simulated walk goes round a circle: wait until the hips are well away from the origin.
	var away := func() -> bool:
		var o := receiver.get_bone_global_transform(0, 0).origin
		return Vector2(o.x, o.z).length() > 0.2
	check(await wait_until(away, 15.0), "the hips walked away from the origin")
	var id := receiver.zero_position(0)
	check(id != 0, "a request id")
	check(await wait_until(func(): return not final_reply(replies, id).is_empty()), "a final reply arrived")
	var mine := replies.filter(func(r): return r[0] == id)
	check_eq(mine.size(), 2, "response and result")
	if mine.size() == 2:
		check_eq(mine[0].slice(1, 4), ["ZeroPosition", "response", 0], "first the response")
		check_eq(mine[1].slice(1, 4), ["ZeroPosition", "result", 0], "then the result, code 0")
	# The simulator computes each frame one period ahead, so the second frame after the Result is
	# the first one certainly produced after the zeroing.
	var after: int = receiver.get_avatars()[0]["last_frame_index"] + 2
	check(await wait_until(func(): return receiver.get_avatars()[0]["last_frame_index"] >= after), "a newer frame")
	var hips := receiver.get_bone_global_transform(0, 0).origin
	check(Vector2(hips.x, hips.z).length() < 0.1, "hips at the origin after ZeroPosition, got %s" % str(hips))
	var other := receiver.resume_original_posture("chr00")
	check(other != id, "each request has its own id")
	check(await wait_until(func(): return not final_reply(replies, other).is_empty()), "resume_original_posture answered")
	for method in ["start_capture", "stop_capture"]:
		var rid: int = receiver.call(method)
		check(await wait_until(func(): return not final_reply(replies, rid).is_empty()), method + " answered")
		check_eq(final_reply(replies, rid)[3], 0, method + " code 0")


func test_calibration_reports_its_progress() -> void:
	var receiver := make_receiver()
	var replies := record_replies(receiver)
	var progress: Array = []
	receiver.calibration_progress.connect(func(id: int, poses: PackedStringArray, pose: String, step: String, value: int):
		progress.append([id, poses, pose, step, value]))
	add_child(receiver)
	var id := receiver.calibrate("", false)
	check(await wait_until(func(): return not final_reply(replies, id).is_empty(), 20.0), "calibration finished")
	check_eq(final_reply(replies, id).slice(1, 4), ["CalibrateMotion", "result", 0], "result code 0")
	check(progress.size() >= 3, "progress signals")
	if progress.size() >= 3:
		check_eq(progress[0][3], "PreparePoses", "the pose list comes first")
		check_eq(progress[0][1].size(), 2, "two poses")
		var countdowns := progress.filter(func(p): return p[3] == "PreparePose").map(func(p): return p[4])
		check_eq(countdowns, [3, 2, 1, 3, 2, 1], "a countdown before each pose")
		var collected := progress.filter(func(p): return p[3] == "PoseCollect")
		check_eq(collected.back()[4], 100, "collection ends at 100")
		check(progress.all(func(p): return p[0] == id), "every progress carries the request id")
	var progress_replies := replies.filter(func(r): return r[0] == id and r[2] == "progress")
	check_eq(progress_replies.size(), progress.size(), "command_replied reports each progress too")


func test_recording_a_take_in_axis_studio() -> void:
	var receiver := make_receiver()
	var replies := record_replies(receiver)
	var changes: Array = []
	receiver.axis_recording_changed.connect(func(recording: bool, take: String, path: String):
		changes.append([recording, take, path]))
	add_child(receiver)
	# A take never overwrites a file (a name in use becomes godot_take-2): clear a failed run's.
	DirAccess.remove_absolute(ProjectSettings.globalize_path("user://axis_simulator_takes/godot_take.axcap"))
	var id := receiver.start_recording("godot_take")
	check(await wait_until(func(): return not final_reply(replies, id).is_empty()), "start answered")
	check_eq(final_reply(replies, id)[3], 0, "start code 0")
	check(await wait_until(func(): return changes.size() >= 1), "recording started")
	check(receiver.is_axis_recording(), "is_axis_recording while recording")
	await wait_frames(10)
	id = receiver.stop_recording()
	check(await wait_until(func(): return not final_reply(replies, id).is_empty()), "stop answered")
	check(await wait_until(func(): return changes.size() >= 2), "recording stopped")
	check(not receiver.is_axis_recording(), "not recording after the stop")
	check_eq(changes.size(), 2, "one change each way (RecordStoped and RecordFinished are one stop)")
	if changes.size() == 2:
		check_eq(changes[0].slice(0, 2), [true, "godot_take"], "started with the take name")
		check_eq(changes[1].slice(0, 2), [false, "godot_take"], "stopped")
		var path: String = changes[1][2]
		check(path.ends_with("godot_take.axcap"), "path of the take, got " + path)
		check(FileAccess.file_exists(path), "the simulator wrote the take")
		check(FileAccess.get_file_as_bytes(path).size() > 64, "the take holds frames")
		DirAccess.remove_absolute(path)


func test_commands_without_a_running_receiver_fail_with_a_reason() -> void:
	var receiver := make_receiver()
	receiver.autostart = false
	var replies := record_replies(receiver)
	add_child(receiver)
	var id := receiver.zero_position("")
	check(await wait_until(func(): return not final_reply(replies, id).is_empty()), "a final reply")
	var r := final_reply(replies, id)
	if not r.is_empty():
		check_eq(r[2], "send_failed", "send_failed stage")
		check(r[4] != "", "with a message")


func test_axis_studio_row_buttons_drive_the_receiver_and_show_the_replies() -> void:
	var Row: GDScript = load("res://addons/axis_mocap/editor/axis_studio_row.gd")
	var row = Row.new()
	add_child(row)
	check(row.zero_button.disabled, "buttons disabled without a receiver")
	var receiver := make_receiver()
	var replies := record_replies(receiver)
	add_child(receiver)
	row.set_receiver(receiver)
	check(not row.zero_button.disabled, "buttons enabled with a receiver")
	row.zero_button.pressed.emit()
	check(await wait_until(func(): return row.status_label.text == "ZeroPosition: done"), "zero shows done, got " + row.status_label.text)
	check_eq(replies.filter(func(r): return r[1] == "ZeroPosition" and r[2] == "result").size(), 1, "one ZeroPosition result")
	row.calibrate_button.pressed.emit()
	var saw_progress: bool = await wait_until(func(): return row.calibration_bar.visible and row.calibration_bar.value > 0, 20.0)
	check(saw_progress, "calibration progress shown")
	check(await wait_until(func(): return row.status_label.text == "CalibrateMotion: done", 20.0), "calibration done")
	check(not row.calibration_bar.visible, "progress bar hidden after the result")
	# The panel's Record button records in Axis Studio too when asked.
	row.editor_recording_changed(true, "ignored")
	await wait_frames(5)
	check(not receiver.is_axis_recording(), "not recording in Axis Studio unless the box is ticked")
	row.record_too_check.button_pressed = true
	DirAccess.remove_absolute(ProjectSettings.globalize_path("user://axis_simulator_takes/panel_take.axcap"))
	row.editor_recording_changed(true, "panel_take")
	check(await wait_until(func(): return receiver.is_axis_recording()), "Axis Studio records with the panel")
	check(await wait_until(func(): return row.axis_recording_label.text == "● Axis Studio: recording panel_take"),
			"row shows the take, got " + row.axis_recording_label.text)
	row.editor_recording_changed(false, "")
	check(await wait_until(func(): return not receiver.is_axis_recording()), "Axis Studio stops with the panel")
	check(await wait_until(func(): return row.axis_recording_label.text == ""), "row shows the stop")
	DirAccess.remove_absolute(ProjectSettings.globalize_path("user://axis_simulator_takes/panel_take.axcap"))
