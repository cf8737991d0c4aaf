# The plugin inside a real (headless) editor: a copy of the demo project with a probe plugin next
# to ours opens main.tscn, then the probe drives the mapping inspector and the Axis Mocap panel the
# way a click would (calling the handlers the buttons are connected to) and reports what happened
# in one "PROBE_RESULT {json}" line: the table's rows and validation, Clear undone with Ctrl+Z,
# the simulator switch and live preview, Record / Stop / Play into the AnimationPlayer, and the
# live Calc plot and CSV export with the panel open.
extends "res://test_case.gd"

const PROBE_PLUGIN_CFG := """[plugin]
name="probe"
description="test probe"
author="tests"
version="1"
script="probe.gd"
"""

const PROBE_SCRIPT := """@tool
extends EditorPlugin

var result := {}


func _enter_tree() -> void:
	_run.call_deferred()


func _frames(n: int) -> void:
	for i in n:
		await get_tree().process_frame


func _find(root: Node, script_path: String) -> Node:
	for n in root.find_children("*", "", true, false):
		var s: Script = n.get_script()
		if s != null and s.resource_path == script_path:
			return n
	return null


func _run() -> void:
	var deadline := Time.get_ticks_msec() + 20000
	while EditorInterface.get_edited_scene_root() == null and Time.get_ticks_msec() < deadline:
		await _frames(1)
	await _frames(10)
	var root := EditorInterface.get_edited_scene_root()
	result.scene_open = root != null
	if root == null:
		_finish()
		return
	var performer: Node = root.get_node("Performer0")
	var modifier: Node = performer.modifier
	var mocap: Resource = modifier.mocap_skeleton

	# Inspector: edit the modifier, find our table.
	EditorInterface.edit_node(modifier)
	await _frames(5)
	var table: Node = _find(EditorInterface.get_inspector(), "res://addons/axis_mocap/editor/mapping_editor.gd")
	result.inspector_table = table != null
	if table != null:
		result.rows = table._row_options.size()
		result.summary = table._summary.text
		var lines := []
		for l in table._problems.get_children():
			if not l.is_queued_for_deletion():
				lines.append(l.text)
		result.problems = lines
		var mapped_before: int = mocap.bone_map.size()
		table._on_clear()
		result.after_clear = mocap.bone_map.size()
		# Ctrl+Z, as the user would press it: the editor's undo goes through EditorUndoRedoManager.
		var ev := InputEventKey.new()
		ev.keycode = KEY_Z
		ev.ctrl_pressed = true
		ev.pressed = true
		Input.parse_input_event(ev)
		var up := ev.duplicate()
		up.pressed = false
		Input.parse_input_event(up)
		await _frames(5)
		result.after_undo = mocap.bone_map.size()
		result.mapped_before = mapped_before
		result.summary_after_undo = table._summary.text

	# Panel: simulator on, record a take, play it.
	var dock: Node = _find(EditorInterface.get_base_control(), "res://addons/axis_mocap/editor/mocap_dock.gd")
	result.dock = dock != null
	if dock == null:
		_finish()
		return
	var receiver: Node = root.get_node("AxisMocapReceiver")
	dock._on_simulate_toggled(true)
	result.simulate = receiver.simulate
	deadline = Time.get_ticks_msec() + 10000
	while not modifier.has_pose() and Time.get_ticks_msec() < deadline:
		await _frames(1)
	result.modifier_posed_in_editor = modifier.has_pose()
	await _frames(30)
	dock._update_status(receiver)
	result.status = dock._status.text
	result.avatar_rows = dock._avatar_tree.get_root().get_child_count() if dock._avatar_tree.get_root() else 0
	var mi: int = dock._modifiers.find(modifier)
	result.modifier_listed = mi >= 0
	if mi >= 0:
		dock._modifier_option.select(mi)
	dock._on_record_pressed()
	result.recording = dock.session.is_recording()
	deadline = Time.get_ticks_msec() + 10000
	while dock.session.recorded_frames() < 30 and Time.get_ticks_msec() < deadline:
		await _frames(1)
	dock._on_record_pressed()
	# Stop returns at once; the take is written on a worker while the panel shows its progress.
	result.saving_status = dock._record_status.text
	deadline = Time.get_ticks_msec() + 20000
	while dock.session.is_finishing() and Time.get_ticks_msec() < deadline:
		await _frames(1)
	var player: AnimationPlayer = root.get_node("AnimationPlayer")
	result.record_status = dock._record_status.text
	result.take_in_player = player.has_animation("mocap/take_001")
	result.library_file = FileAccess.file_exists("res://mocap_takes.res")
	dock._on_play_pressed()
	result.playing = player.is_playing()
	result.modifier_off_while_playing = not modifier.active
	dock._on_play_pressed()
	result.modifier_back_on = modifier.active

	# The live Calc plot and the CSV export: the demo's receiver already simulates BVH and Calc
	# together (simulator_packets saved in main.tscn); show the panel.
	result.simulator_packets = receiver.simulator_packets
	for b in EditorInterface.get_base_control().find_children("*", "Button", true, false):
		if b.text == "Axis Mocap" and b.toggle_mode:
			b.button_pressed = true
	await _frames(5)
	result.dock_visible = dock.is_visible_in_tree()
	deadline = Time.get_ticks_msec() + 10000
	while dock.sampler.buffer.visible_count() < 10 and Time.get_ticks_msec() < deadline:
		await _frames(1)
	result.plot_samples = dock.sampler.buffer.visible_count()
	result.csv_frames = dock.calc.frame_count()
	dock._on_export_file_selected(ProjectSettings.globalize_path("res://calc_probe.csv"))
	result.export_status = dock._export_status.text
	var csv_text := FileAccess.get_file_as_string("res://calc_probe.csv")
	result.csv_header_start = csv_text.substr(0, 100)
	result.csv_lines = csv_text.strip_edges().split("\n").size()
	# Through the panel's Calc tap: consecutive frame indices, whatever the editor's redraw rate.
	var gaps := 0
	var previous := -1
	for line in csv_text.strip_edges().split("\n").slice(1):
		var index := int(line.split(",")[3])
		gaps += 1 if previous >= 0 and index != previous + 1 else 0
		previous = index
	result.csv_gaps = gaps
	# The avatar list once both rates are measured: BVH and Calc fps side by side.
	deadline = Time.get_ticks_msec() + 5000
	while float(receiver.get_avatars()[0].get("calc_fps", 0.0)) <= 0.0 and Time.get_ticks_msec() < deadline:
		await _frames(1)
	dock._update_status(receiver)
	var titles := []
	for c in dock._avatar_tree.columns:
		titles.append(dock._avatar_tree.get_column_title(c))
	result.avatar_titles = titles
	var row: TreeItem = dock._avatar_tree.get_root().get_child(0)
	result.avatar_fps = row.get_text(titles.find("fps"))
	result.avatar_calc_fps = row.get_text(titles.find("Calc fps"))
	result.simulator_rate = receiver.simulator_rate
	dock._on_simulate_toggled(false)
	_finish()


func _finish() -> void:
	print("PROBE_RESULT " + JSON.stringify(result))
	get_tree().quit()
"""


func _copy(from: String, to: String) -> void:
	DirAccess.make_dir_recursive_absolute(to.get_base_dir())
	DirAccess.copy_absolute(from, to)


func _copy_tree(from: String, to: String) -> void:
	for f in DirAccess.get_files_at(from):
		if f != "project.godot":
			_copy(from.path_join(f), to.path_join(f))
	for d in DirAccess.get_directories_at(from):
		if d != "addons" and not d.begins_with("."):
			_copy_tree(from.path_join(d), to.path_join(d))


func test_inspector_and_panel_in_a_real_editor() -> void:
	if not require_editor_build():
		return
	var demo := ProjectSettings.globalize_path("res://").path_join("../../../demo_project").simplify_path()
	var addon := ProjectSettings.globalize_path("res://").path_join("../../../addons/axis_mocap").simplify_path()
	if not FileAccess.file_exists(demo.path_join("main.tscn")):
		skip("demo_project/ not found")
		return
	var dir := ProjectSettings.globalize_path("user://editor_probe_%d" % Time.get_ticks_usec())
	# Every file of the demo but its copied addon and import cache, so new scenes come along.
	_copy_tree(demo, dir)
	var project := FileAccess.get_file_as_string(demo.path_join("project.godot")).replace(
			'enabled=PackedStringArray("res://addons/axis_mocap/plugin.cfg")',
			'enabled=PackedStringArray("res://addons/axis_mocap/plugin.cfg", "res://addons/probe/plugin.cfg")')
	check(project.contains("addons/probe"), "probe plugin enabled in the copy")
	var pf := FileAccess.open(dir.path_join("project.godot"), FileAccess.WRITE)
	pf.store_string(project)
	pf.close()
	DirAccess.make_dir_recursive_absolute(dir.path_join("addons/probe"))
	var cfg := FileAccess.open(dir.path_join("addons/probe/plugin.cfg"), FileAccess.WRITE)
	cfg.store_string(PROBE_PLUGIN_CFG)
	cfg.close()
	var script := FileAccess.open(dir.path_join("addons/probe/probe.gd"), FileAccess.WRITE)
	script.store_string(PROBE_SCRIPT)
	script.close()
	check_eq(OS.execute("ln", PackedStringArray(["-s", addon, dir.path_join("addons/axis_mocap")])), 0, "addon linked")
	DirAccess.make_dir_recursive_absolute(dir.path_join(".godot"))
	var ext := FileAccess.open(dir.path_join(".godot/extension_list.cfg"), FileAccess.WRITE)
	ext.store_line("res://addons/axis_mocap/axis_mocap.gdextension")
	ext.close()

	var output: Array = []
	OS.execute(OS.get_executable_path(), PackedStringArray(["--headless", "--editor", "--path", dir, "--quit-after", "6000", "res://main.tscn"]), output, true)
	var log := "\n".join(output)
	var bad := PackedStringArray()
	for line in log.split("\n"):
		if line.contains("SCRIPT ERROR") or line.contains("Parse Error") or line.contains("Compile Error"):
			bad.append(line)
	check(bad.is_empty(), "no script errors in the editor:\n" + "\n".join(bad))
	var report: Dictionary = {}
	for line in log.split("\n"):
		if line.begins_with("PROBE_RESULT "):
			var parsed: Variant = JSON.parse_string(line.trim_prefix("PROBE_RESULT "))
			if parsed is Dictionary:
				report = parsed
	if not check(not report.is_empty(), "the probe reported; log tail:\n" + log.right(2000)):
		return
	print("    probe: " + JSON.stringify(report))
	check(bool(report.get("scene_open", false)), "main.tscn is open in the editor")
	check(bool(report.get("inspector_table", false)), "the modifier's inspector shows the mapping table")
	check_eq(int(report.get("rows", 0)), 59, "one row per Axis bone")
	check(String(report.get("summary", "")).ends_with("Axis bones mapped"), "summary line: %s" % report.get("summary", ""))
	check_eq(report.get("problems", []), ["Mapping is valid."], "the demo rig's mapping validates")
	check_eq(int(report.get("after_clear", -1)), 0, "Clear empties the map")
	check(int(report.get("after_undo", 0)) > 40 and int(report.get("after_undo", 0)) == int(report.get("mapped_before", -1)),
			"Ctrl+Z (the editor's undo history) restores it: %s of %s" % [report.get("after_undo"), report.get("mapped_before")])
	check_eq(String(report.get("summary_after_undo", "")), String(report.get("summary", "")), "the table refreshes after undo")
	check(bool(report.get("dock", false)), "the Axis Mocap panel exists")
	check(bool(report.get("simulate", false)), "the simulator switch sets simulate")
	check(bool(report.get("modifier_posed_in_editor", false)), "live preview: the modifier poses the rig in the editor")
	check(String(report.get("status", "")).begins_with("Simulator"), "status line: %s" % report.get("status", ""))
	check_eq(int(report.get("avatar_rows", 0)), 1, "one avatar row (the receiver's simulator_avatars)")
	check(bool(report.get("modifier_listed", false)), "the panel lists the saved modifier")
	check(bool(report.get("recording", false)), "Record starts a take")
	check(String(report.get("saving_status", "")).begins_with("Saving take_001"), "the panel shows the take being written: %s" % report.get("saving_status", ""))
	check(bool(report.get("take_in_player", false)), "Stop puts mocap/take_001 in the AnimationPlayer: %s" % report.get("record_status", ""))
	check(bool(report.get("library_file", false)), "and saves res://mocap_takes.res")
	check(bool(report.get("playing", false)), "Play take plays it")
	check(bool(report.get("modifier_off_while_playing", false)), "with the modifier switched off")
	check(bool(report.get("modifier_back_on", false)), "stopping playback switches it back on")
	check(bool(report.get("dock_visible", false)), "the panel opens from its bottom-bar button")
	check_eq(int(report.get("simulator_packets", -1)), AxisMocapReceiver.SIMULATOR_PACKETS_BVH_AND_CALC, "the demo simulates BVH and Calc")
	check(int(report.get("plot_samples", 0)) >= 10, "the live Calc plot fills from the stream (%s samples)" % report.get("plot_samples"))
	check(int(report.get("csv_frames", 0)) > 0, "the panel keeps Calc frames for export")
	check_eq(int(report.get("csv_gaps", -1)), 0, "the export has every Calc frame, no frame_index gap")
	check(String(report.get("csv_header_start", "")).begins_with("Timestamp,Avatar-Index,Avatar-Name,Frame-Index,Hips-Sensor-Lost"),
			"Export CSV writes the core's columns: %s" % report.get("csv_header_start", ""))
	check(int(report.get("csv_lines", 0)) == int(report.get("csv_frames", -1)) + 1,
			"header plus the kept frames (%s lines, %s frames): %s" % [report.get("csv_lines"), report.get("csv_frames"), report.get("export_status")])
	var titles: Array = report.get("avatar_titles", [])
	check(titles.has("fps") and titles.has("Calc fps"), "the avatar list has fps and Calc fps columns: %s" % str(titles))
	# Counted together the two kinds read twice the rate; a quarter of it tells the two apart.
	var rate := float(report.get("simulator_rate", 0))
	check_near(float(report.get("avatar_fps", "0")), rate, rate / 4, "the avatar's fps is the BVH rate")
	check_near(float(report.get("avatar_calc_fps", "0")), rate, rate / 4, "its Calc fps the Calc rate")
	OS.execute("rm", PackedStringArray(["-rf", dir]))
