@tool
extends EditorPlugin
## Takes the user guide's editor screenshots in a real editor (see capture.sh): opens the demo's
## main.tscn, selects a saved AxisMocapModifier3D (the mapping inspector), switches the panel's
## simulator on and records a take (the bottom panel while recording), lets the Calc plot fill,
## and saves each as a PNG cut from the editor window. Drives the panel the way a click would, by
## calling the handlers its buttons are connected to.

var _out_dir := OS.get_environment("AXIS_SCREENSHOT_DIR")


func _enter_tree() -> void:
	_run.call_deferred()


func _seconds(s: float) -> void:
	var until := Time.get_ticks_msec() + int(s * 1000.0)
	while Time.get_ticks_msec() < until:
		await get_tree().process_frame


## Saves the part of the editor window covered by `control` (the whole window when null).
func _shot(file: String, control: Control) -> void:
	await RenderingServer.frame_post_draw
	var image := EditorInterface.get_base_control().get_viewport().get_texture().get_image()
	if control != null:
		var r := Rect2i(control.get_global_rect()).intersection(Rect2i(Vector2i.ZERO, image.get_size()))
		image = image.get_region(r)
	var path := _out_dir.path_join(file)
	var err := image.save_png(path)
	print("SCREENSHOT %s %dx%d %s" % [path, image.get_width(), image.get_height(), error_string(err)])


func _run() -> void:
	var deadline := Time.get_ticks_msec() + 60000
	while EditorInterface.get_edited_scene_root() == null and Time.get_ticks_msec() < deadline:
		await get_tree().process_frame
	await _seconds(3.0)
	var root := EditorInterface.get_edited_scene_root()
	if root == null:
		print("SCREENSHOT_FAILED no scene open")
		get_tree().quit(1)
		return
	var modifier := root.get_node(^"Performer0/Skeleton3D/AxisMocapModifier3D") as AxisMocapModifier3D
	var receiver := root.get_node(^"AxisMocapReceiver") as AxisMocapReceiver

	# 1. The mapping inspector of a saved modifier, as after clicking it in the Scene dock.
	EditorInterface.get_selection().clear()
	EditorInterface.get_selection().add_node(modifier)
	EditorInterface.edit_node(modifier)
	await _seconds(1.5)
	await _shot("editor_mapping_inspector.png", EditorInterface.get_inspector())

	# 2. The editor with the simulator on: the saved rigs move (live preview); the idle ones stand.
	# The panel names itself "AxisMocap" (mocap_dock.gd).
	var dock := EditorInterface.get_base_control().find_child("AxisMocap", true, false) as Control
	if dock == null:
		print("SCREENSHOT_FAILED no Axis Mocap panel")
		get_tree().quit(1)
		return
	for b in EditorInterface.get_base_control().find_children("*", "Button", true, false):
		if (b as Button).text == "Axis Mocap" and (b as Button).toggle_mode:
			(b as Button).button_pressed = true
	dock.call(&"_on_simulate_toggled", true)
	deadline = Time.get_ticks_msec() + 10000
	while not modifier.has_pose() and Time.get_ticks_msec() < deadline:
		await get_tree().process_frame
	await _seconds(3.0)
	await _shot("editor_overview.png", null)

	# 3. The bottom panel while recording. The Script screen renders no 3D viewport, which keeps
	# a software-rendered editor (Xvfb, llvmpipe) fast enough for a smooth plot.
	EditorInterface.set_main_screen_editor("Script")
	var modifiers: Array = dock.get(&"_modifiers")
	var option := dock.get(&"_modifier_option") as OptionButton
	if modifiers.find(modifier) >= 0:
		option.select(modifiers.find(modifier))
	dock.call(&"_on_record_pressed")
	await _seconds(6.0)
	await _shot("editor_panel_recording.png", dock)
	dock.call(&"_on_record_pressed")

	# 4. The Calc plot after a few more seconds of simulated BVH + Calc.
	await _seconds(6.0)
	await _shot("editor_calc_plot.png", dock.get(&"_plot") as Control)
	dock.call(&"_on_simulate_toggled", false)
	print("SCREENSHOTS_DONE")
	get_tree().quit(0)
