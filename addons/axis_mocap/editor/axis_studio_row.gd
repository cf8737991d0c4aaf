@tool
extends VBoxContainer
## The "Axis Studio" row of the Axis Mocap panel: buttons that drive Axis Studio through the
## selected AxisMocapReceiver (back to origin, calibrate, capture, resume posture), the state of the
## last command and the calibration progress. With "Record in Axis Studio too", the panel's Record
## button also records a take of the same name in Axis Studio (see editor_recording_changed()).

const COLOR_OK := Color(0.45, 0.85, 0.45)
const COLOR_WAIT := Color(1.0, 0.8, 0.35)
const COLOR_BAD := Color(1.0, 0.4, 0.35)

var zero_button: Button
var calibrate_button: Button
var start_capture_button: Button
var stop_capture_button: Button
var resume_button: Button
var record_too_check: CheckBox
var status_label: Label
var axis_recording_label: Label  # Axis Studio's own recording state, from its notifications
var calibration_bar: ProgressBar

var _receiver: Node
var _commands := {}  # request id -> command name, for the requests this row sent


func _init() -> void:
	var buttons := HBoxContainer.new()
	buttons.add_child(_label("Axis Studio"))
	zero_button = _button(
		buttons,
		"Zero",
		"Bring the performer back to the origin (ZeroPosition).",
		func(): _sent(_receiver.zero_position(""))
	)
	calibrate_button = _button(
		buttons,
		"Calibrate",
		"Run Axis Studio's calibration (CalibrateMotion, automatic).",
		func(): _sent(_receiver.calibrate("", false))
	)
	start_capture_button = _button(
		buttons, "Start capture", "Start capturing in Axis Studio.", func(): _sent(_receiver.start_capture())
	)
	stop_capture_button = _button(
		buttons,
		"Stop capture",
		"Stop capturing in Axis Studio (sensors hibernate).",
		func(): _sent(_receiver.stop_capture())
	)
	resume_button = _button(
		buttons,
		"Resume posture",
		"Resume the performer's original posture.",
		func(): _sent(_receiver.resume_original_posture(""))
	)
	add_child(buttons)
	var state := HBoxContainer.new()
	status_label = _label("No command sent")
	status_label.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	status_label.clip_text = true
	state.add_child(status_label)
	axis_recording_label = _label("")
	state.add_child(axis_recording_label)
	calibration_bar = ProgressBar.new()
	calibration_bar.custom_minimum_size.x = 90
	calibration_bar.visible = false
	state.add_child(calibration_bar)
	record_too_check = CheckBox.new()
	record_too_check.text = "Record in Axis Studio too"
	record_too_check.tooltip_text = (
		"The panel's Record button also starts and stops a take of the " + "same name in Axis Studio."
	)
	state.add_child(record_too_check)
	add_child(state)
	_update_enabled()


func set_receiver(receiver: Node) -> void:
	if _receiver == receiver:
		return
	if _receiver != null and is_instance_valid(_receiver):
		_receiver.command_replied.disconnect(_on_command_replied)
		_receiver.calibration_progress.disconnect(_on_calibration_progress)
		_receiver.axis_recording_changed.disconnect(_on_axis_recording_changed)
	_receiver = receiver
	_commands.clear()
	if _receiver != null:
		_receiver.command_replied.connect(_on_command_replied)
		_receiver.calibration_progress.connect(_on_calibration_progress)
		_receiver.axis_recording_changed.connect(_on_axis_recording_changed)
	_update_enabled()


## Called by the panel when its own recording starts (take_name) or stops.
func editor_recording_changed(recording: bool, take_name: String) -> void:
	if _receiver == null or not record_too_check.button_pressed:
		return
	_sent(_receiver.start_recording(take_name) if recording else _receiver.stop_recording())


func _sent(id: int) -> void:
	_commands[id] = ""
	_show("Sent (request %d)…" % id, COLOR_WAIT)


func _on_command_replied(id: int, command: String, stage: String, code: int, message: String) -> void:
	if not _commands.has(id):
		return
	match stage:
		"response":
			_show("%s: accepted" % command, COLOR_WAIT)
		"progress":
			pass  # shown by _on_calibration_progress
		"result":
			_commands.erase(id)
			calibration_bar.visible = false
			var text := "%s: done" % command if code == 0 else "%s: failed, code %d" % [command, code]
			_show(text + (" (%s)" % message if message != "" else ""), COLOR_OK if code == 0 else COLOR_BAD)
		_:
			_commands.erase(id)
			calibration_bar.visible = false
			_show("%s: %s" % [command, message], COLOR_BAD)


func _on_calibration_progress(id: int, poses: PackedStringArray, pose: String, step: String, value: int) -> void:
	if not _commands.has(id):
		return
	calibration_bar.visible = true
	var index := maxi(poses.find(pose), 0)
	match step:
		"PreparePoses":
			calibration_bar.value = 0
			_show("Calibration: %s" % ", ".join(poses), COLOR_WAIT)
		"PreparePose":
			_show("Calibration: %s in %d" % [pose, value], COLOR_WAIT)
		"PoseCollect":
			calibration_bar.value = 100.0 * (index + value / 100.0) / maxi(poses.size(), 1)
			_show("Calibration: collecting %s, %d%%" % [pose, value], COLOR_WAIT)


func _on_axis_recording_changed(recording: bool, take_name: String, _path: String) -> void:
	axis_recording_label.text = "● Axis Studio: recording %s" % take_name if recording else ""
	axis_recording_label.add_theme_color_override(&"font_color", COLOR_BAD)


func _update_enabled() -> void:
	for b in [zero_button, calibrate_button, start_capture_button, stop_capture_button, resume_button]:
		b.disabled = _receiver == null


func _show(text: String, color: Color) -> void:
	status_label.text = text
	status_label.add_theme_color_override(&"font_color", color)


func _button(row: HBoxContainer, text: String, tip: String, action: Callable) -> Button:
	var b := Button.new()
	b.text = text
	b.tooltip_text = tip
	b.pressed.connect(action)
	row.add_child(b)
	return b


func _label(text: String) -> Label:
	var l := Label.new()
	l.text = text
	return l
