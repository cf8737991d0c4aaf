@tool
extends HSplitContainer
## The "Axis Mocap" bottom panel: connection status and per-avatar stats, connect/disconnect, the
## simulator switch, Record/Stop into an AnimationPlayer's library, the live Calc plot and the CSV
## export. It works on the nodes of the open scene and keeps no state of its own in the scene.

const MappingActions := preload("res://addons/axis_mocap/editor/mapping_actions.gd")
const MappingModel := preload("res://addons/axis_mocap/editor/mapping_model.gd")
const TakeSession := preload("res://addons/axis_mocap/editor/take_session.gd")
const CalcSampler := preload("res://addons/axis_mocap/editor/calc_sampler.gd")
const CalcPlot := preload("res://addons/axis_mocap/editor/calc_plot.gd")
const AxisStudioRow := preload("res://addons/axis_mocap/editor/axis_studio_row.gd")

const DEFAULT_LIBRARY_PATH := "res://mocap_takes.res"
const STATS_INTERVAL := 0.25
const COLOR_OK := Color(0.45, 0.85, 0.45)
const COLOR_WAIT := Color(1.0, 0.8, 0.35)
const COLOR_OFF := Color(0.7, 0.7, 0.7)
const COLOR_REC := Color(1.0, 0.35, 0.3)

var undo_redo: EditorUndoRedoManager
var session := TakeSession.new()
var sampler := CalcSampler.new()
## The avatar's Calc frames for Export CSV, written by the C++ writer of `axis-mocap csv`.
var csv := AxisMocapCalcCsv.new()

var _scene_root: Node
var _receivers: Array[Node] = []
var _modifiers: Array[Node] = []
var _players: Array[Node] = []
var _stats_timer := 0.0
var _clock := 0.0
var _avatar_ids := PackedInt32Array()

var _receiver_option: OptionButton
var _status: Label
var _connect_button: Button
var _simulate_check: CheckButton
var _avatar_tree: Tree
var _modifier_option: OptionButton
var _player_option: OptionButton
var _take_edit: LineEdit
var _library_edit: LineEdit
var _bvh_check: CheckBox
var _record_button: Button
var _play_button: Button
var _record_status: Label
var _plot_avatar: OptionButton
var _plot_part: OptionButton
var _plot_quantity: OptionButton
var _plot: CalcPlot
var _export_button: Button
var _export_status: Label
var _file_dialog: EditorFileDialog
var _axis_studio_row: AxisStudioRow


func _init() -> void:
	name = "AxisMocap"
	custom_minimum_size = Vector2(0, 240)
	_build()


func _ready() -> void:
	session.take_finished.connect(_on_take_finished)


func _exit_tree() -> void:
	if session.is_recording():
		session.stop()
	session.stop_playback()


## Called by the plugin when the edited scene changes (and at start).
func set_scene_root(root: Node) -> void:
	if session.is_recording() and root != _scene_root:
		# The recorded nodes are going away with the old scene: save what there is.
		session.stop()
	session.stop_playback()
	_scene_root = root
	refresh_scene()


func refresh_scene() -> void:
	_receivers = MappingModel.nodes_of_class(_scene_root, "AxisMocapReceiver")
	_modifiers = MappingModel.nodes_of_class(_scene_root, "AxisMocapModifier3D")
	_players = MappingModel.nodes_of_class(_scene_root, "AnimationPlayer")
	_fill_nodes(_receiver_option, _receivers, "(no AxisMocapReceiver in the scene)")
	_fill_nodes(_modifier_option, _modifiers, "(no AxisMocapModifier3D in the scene)")
	_fill_nodes(_player_option, _players, "(no AnimationPlayer in the scene)")
	_on_receiver_selected(_receiver_option.selected)
	if _scene_root != null:
		print_verbose(
			(
				"Axis Mocap panel: %d receiver(s), %d modifier(s), %d AnimationPlayer(s) in %s"
				% [_receivers.size(), _modifiers.size(), _players.size(), _scene_root.scene_file_path]
			)
		)


func get_receiver() -> AxisMocapReceiver:
	var i := _receiver_option.selected
	if i < 0 or i >= _receivers.size() or not is_instance_valid(_receivers[i]):
		return null
	return _receivers[i] as AxisMocapReceiver


func _fill_nodes(option: OptionButton, nodes: Array[Node], empty_text: String) -> void:
	var previous := option.get_item_text(option.selected) if option.selected >= 0 else ""
	option.clear()
	for i in nodes.size():
		option.add_item(_node_label(nodes[i]), i)
	if nodes.is_empty():
		option.add_item(empty_text, 0)
		option.disabled = true
		return
	option.disabled = false
	for i in option.item_count:
		if option.get_item_text(i) == previous:
			option.select(i)
			return
	option.select(0)


func _node_label(node: Node) -> String:
	if _scene_root != null and (_scene_root == node or _scene_root.is_ancestor_of(node)):
		return String(_scene_root.get_path_to(node)) if node != _scene_root else String(node.name)
	return String(node.name)


# --- UI construction -----------------------------------------------------------------------------


func _build() -> void:
	var left := VBoxContainer.new()
	left.custom_minimum_size.x = 380
	add_child(left)

	var recv_row := HBoxContainer.new()
	recv_row.add_child(_label("Receiver"))
	_receiver_option = OptionButton.new()
	_receiver_option.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	_receiver_option.item_selected.connect(_on_receiver_selected)
	recv_row.add_child(_receiver_option)
	var rescan := Button.new()
	rescan.text = "Rescan"
	rescan.tooltip_text = "Look for receivers, modifiers and AnimationPlayers in the open scene again."
	rescan.pressed.connect(refresh_scene)
	recv_row.add_child(rescan)
	left.add_child(recv_row)

	var conn_row := HBoxContainer.new()
	_status = _label("No receiver")
	_status.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	_status.clip_text = true
	conn_row.add_child(_status)
	_simulate_check = CheckButton.new()
	_simulate_check.text = "Simulator"
	_simulate_check.tooltip_text = "Run the built-in simulator in-process instead of connecting to Axis Studio."
	_simulate_check.toggled.connect(_on_simulate_toggled)
	conn_row.add_child(_simulate_check)
	_connect_button = Button.new()
	_connect_button.text = "Connect"
	_connect_button.pressed.connect(_on_connect_pressed)
	conn_row.add_child(_connect_button)
	left.add_child(conn_row)

	_avatar_tree = Tree.new()
	_avatar_tree.columns = 5
	_avatar_tree.column_titles_visible = true
	_avatar_tree.hide_root = true
	for c in 5:
		_avatar_tree.set_column_title(c, ["#", "Avatar", "fps", "latency ms", "missing"][c])
		_avatar_tree.set_column_expand(c, c == 1)
	_avatar_tree.custom_minimum_size.y = 70
	_avatar_tree.size_flags_vertical = Control.SIZE_EXPAND_FILL
	left.add_child(_avatar_tree)
	_axis_studio_row = AxisStudioRow.new()
	left.add_child(_axis_studio_row)

	left.add_child(HSeparator.new())
	var rec_grid := GridContainer.new()
	rec_grid.columns = 2
	rec_grid.add_child(_label("Record"))
	_modifier_option = OptionButton.new()
	_modifier_option.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	_modifier_option.tooltip_text = "The AxisMocapModifier3D whose output is recorded."
	rec_grid.add_child(_modifier_option)
	rec_grid.add_child(_label("Into player"))
	_player_option = OptionButton.new()
	_player_option.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	_player_option.tooltip_text = "Track paths are relative to this AnimationPlayer's root node."
	rec_grid.add_child(_player_option)
	rec_grid.add_child(_label("Take name"))
	_take_edit = LineEdit.new()
	_take_edit.placeholder_text = "take_001 (automatic when empty)"
	rec_grid.add_child(_take_edit)
	rec_grid.add_child(_label("Library file"))
	_library_edit = LineEdit.new()
	_library_edit.text = DEFAULT_LIBRARY_PATH
	_library_edit.tooltip_text = ".res (binary, default) or .tres (text)"
	rec_grid.add_child(_library_edit)
	rec_grid.add_child(_label("BVH"))
	_bvh_check = CheckBox.new()
	_bvh_check.text = "Also write <take>.bvh next to the library"
	_bvh_check.tooltip_text = "The performer's motion on the Axis skeleton the stream uses, for other tools."
	_bvh_check.toggled.connect(func(on: bool) -> void: session.export_bvh = on)
	rec_grid.add_child(_bvh_check)
	left.add_child(rec_grid)

	var rec_row := HBoxContainer.new()
	_record_button = Button.new()
	_record_button.text = "● Record"
	_record_button.pressed.connect(_on_record_pressed)
	rec_row.add_child(_record_button)
	_play_button = Button.new()
	_play_button.text = "▶ Play take"
	_play_button.tooltip_text = "Play the last take with the modifiers switched off."
	_play_button.disabled = true
	_play_button.pressed.connect(_on_play_pressed)
	rec_row.add_child(_play_button)
	_record_status = _label("")
	_record_status.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	_record_status.clip_text = true
	rec_row.add_child(_record_status)
	left.add_child(rec_row)

	var right := VBoxContainer.new()
	right.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	add_child(right)
	var plot_row := HBoxContainer.new()
	plot_row.add_child(_label("Calc plot"))
	_plot_avatar = OptionButton.new()
	_plot_avatar.item_selected.connect(func(_i: int) -> void: _on_plot_selection())
	plot_row.add_child(_plot_avatar)
	_plot_part = OptionButton.new()
	_plot_part.item_selected.connect(func(_i: int) -> void: _on_plot_selection())
	plot_row.add_child(_plot_part)
	_plot_quantity = OptionButton.new()
	for i in CalcSampler.QUANTITIES.size():
		_plot_quantity.add_item(CalcSampler.QUANTITIES[i][0], i)
	_plot_quantity.item_selected.connect(func(_i: int) -> void: _on_plot_selection())
	plot_row.add_child(_plot_quantity)
	var spacer := Control.new()
	spacer.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	plot_row.add_child(spacer)
	_export_button = Button.new()
	_export_button.text = "Export CSV…"
	_export_button.tooltip_text = (
		"Write the Calc frames of this avatar seen since it was chosen (up to 2 minutes) as "
		+ "CSV, with the columns of the CLI's CSV export."
	)
	_export_button.pressed.connect(_on_export_pressed)
	plot_row.add_child(_export_button)
	right.add_child(plot_row)
	_plot = CalcPlot.new()
	_plot.buffer = sampler.buffer
	_plot.size_flags_vertical = Control.SIZE_EXPAND_FILL
	_plot.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	right.add_child(_plot)
	_export_status = _label("")
	right.add_child(_export_status)

	_file_dialog = EditorFileDialog.new()
	_file_dialog.file_mode = EditorFileDialog.FILE_MODE_SAVE_FILE
	_file_dialog.access = EditorFileDialog.ACCESS_FILESYSTEM
	_file_dialog.add_filter("*.csv", "CSV")
	_file_dialog.file_selected.connect(_on_export_file_selected)
	add_child(_file_dialog)


func _label(text: String) -> Label:
	var l := Label.new()
	l.text = text
	return l


# --- live update ---------------------------------------------------------------------------------


func _process(delta: float) -> void:
	if not is_visible_in_tree():
		return
	_clock += delta
	var receiver := get_receiver()
	if receiver != null and receiver.is_inside_tree() and receiver.is_running():
		if sampler.sample(receiver, _clock):
			_plot.queue_redraw()
		csv.capture(receiver.get_calc_frame(sampler.avatar), _clock)
	_stats_timer -= delta
	if _stats_timer <= 0.0:
		_stats_timer = STATS_INTERVAL
		_update_status(receiver)
		_update_recording()


func _update_status(receiver: AxisMocapReceiver) -> void:
	if receiver == null:
		_status.text = "No receiver: add an AxisMocapReceiver node to the scene."
		_status.add_theme_color_override(&"font_color", COLOR_OFF)
		_connect_button.disabled = true
		_simulate_check.disabled = true
		_avatar_tree.clear()
		return
	_connect_button.disabled = false
	_simulate_check.disabled = false
	_simulate_check.set_pressed_no_signal(receiver.simulate)
	var running := receiver.is_running()
	_connect_button.text = "Disconnect" if running else "Connect"
	var udp := receiver.transport == AxisMocapReceiver.TRANSPORT_UDP
	var endpoint := "%s:%d %s" % [receiver.host, receiver.port, "UDP" if udp else "TCP"]
	if not running:
		_status.text = "Stopped (%s)" % endpoint
		_status.add_theme_color_override(&"font_color", COLOR_OFF)
	elif receiver.simulate:
		_status.text = "Simulator: %d avatar(s) at %d Hz" % [receiver.simulator_avatars, receiver.simulator_rate]
		_status.add_theme_color_override(&"font_color", COLOR_OK)
	else:
		var receiving := not receiver.get_avatars().is_empty()
		if receiving:
			_status.text = ("Receiving on %s" if udp else "Connected to %s") % endpoint
			_status.add_theme_color_override(&"font_color", COLOR_OK)
		elif udp:
			# A bound UDP socket counts as connected; what matters is whether anything arrives.
			_status.text = "Listening on %s, nothing received yet" % endpoint
			_status.add_theme_color_override(&"font_color", COLOR_WAIT)
		elif receiver.is_source_connected():
			_status.text = "Connected to %s, no frames yet (is BVH broadcasting on?)" % endpoint
			_status.add_theme_color_override(&"font_color", COLOR_WAIT)
		else:
			_status.text = "Waiting for Axis Studio at %s…" % endpoint
			_status.add_theme_color_override(&"font_color", COLOR_WAIT)
	_update_avatars(receiver.get_avatars() if running else [])


func _update_avatars(avatars: Array) -> void:
	_avatar_tree.clear()
	var root := _avatar_tree.create_item()
	var ids := PackedInt32Array()
	for a: Dictionary in avatars:
		var item := _avatar_tree.create_item(root)
		item.set_text(0, str(a.get("index", 0)))
		item.set_text(1, String(a.get("name", "")))
		item.set_text(2, "%.1f" % float(a.get("fps", 0.0)))
		item.set_text(3, "%.1f" % float(a.get("latency_ms", 0.0)))
		item.set_text(4, str(a.get("frames_missing", 0)))
		ids.append(int(a.get("index", 0)))
	if ids != _avatar_ids:
		_avatar_ids = ids
		var keep := sampler.avatar
		_plot_avatar.clear()
		for i in avatars.size():
			_plot_avatar.add_item("%d %s" % [ids[i], String((avatars[i] as Dictionary).get("name", ""))], ids[i])
		var idx := _plot_avatar.get_item_index(keep)
		if idx >= 0:
			_plot_avatar.select(idx)
		elif _plot_avatar.item_count > 0:
			_plot_avatar.select(0)
			_on_plot_selection()


func _update_recording() -> void:
	if session.is_recording():
		_record_button.text = "■ Stop"
		_record_status.text = "● REC %s: %d frames" % [session.take_name, session.recorded_frames()]
		_record_status.add_theme_color_override(&"font_color", COLOR_REC)
	else:
		_record_button.text = "● Record"
		_play_button.text = "■ Stop playback" if session.is_playing() else "▶ Play take"


# --- actions -------------------------------------------------------------------------------------


func _on_receiver_selected(_index: int) -> void:
	var receiver := get_receiver()
	_plot_part.clear()
	if receiver != null:
		var names := AxisMocapReceiver.get_bone_names(receiver.skeleton_kind)
		for i in names.size():
			_plot_part.add_item(names[i], i)
		_plot_part.select(clampi(sampler.body_part, 0, names.size() - 1))
	_avatar_ids = PackedInt32Array([-1])
	_axis_studio_row.set_receiver(receiver)
	_update_status(receiver)


func _on_connect_pressed() -> void:
	var receiver := get_receiver()
	if receiver == null:
		return
	if receiver.is_running():
		receiver.stop()
	else:
		receiver.start()
	_update_status(receiver)


func _on_simulate_toggled(on: bool) -> void:
	var receiver := get_receiver()
	if receiver == null:
		return
	var was_running := receiver.is_running()
	if was_running:
		receiver.stop()
	MappingActions.new(undo_redo).set_property(
		receiver, &"simulate", on, "Axis Mocap: simulator on" if on else "Axis Mocap: simulator off"
	)
	if was_running or on:
		receiver.start()
	_update_status(receiver)


func _on_record_pressed() -> void:
	if session.is_recording():
		var animation := session.stop()
		_axis_studio_row.editor_recording_changed(false, "")
		if animation == null:
			_record_status.text = session.last_error
		return
	var modifier := _selected(_modifier_option, _modifiers) as AxisMocapModifier3D
	var player := _selected(_player_option, _players) as AnimationPlayer
	if session.start(self, modifier, player, _take_edit.text, _library_edit.text.strip_edges()):
		_record_status.text = "● REC %s" % session.take_name
		_axis_studio_row.editor_recording_changed(true, session.take_name)
		_record_status.add_theme_color_override(&"font_color", COLOR_REC)
	else:
		_record_status.text = session.last_error
		_record_status.add_theme_color_override(&"font_color", COLOR_WAIT)
	_update_recording()


func _on_take_finished(take_name: String, animation: Animation, library_path: String) -> void:
	_record_status.text = "Saved %s (%.1f s) to %s" % [take_name, animation.length, library_path]
	if not session.last_bvh_path.is_empty():
		_record_status.text += " and %s" % session.last_bvh_path.get_file()
	_record_status.add_theme_color_override(&"font_color", COLOR_OK)
	_take_edit.text = ""
	_play_button.disabled = false
	if Engine.is_editor_hint():
		# The recorder saved the library and told the FileSystem dock; the scene now refers to it.
		if session.last_bvh_path.begins_with("res://"):
			EditorInterface.get_resource_filesystem().update_file(session.last_bvh_path)
		EditorInterface.mark_scene_as_unsaved()
	_update_recording()


func _on_play_pressed() -> void:
	if session.is_playing():
		session.stop_playback()
	else:
		var player := _selected(_player_option, _players) as AnimationPlayer
		if not session.play(player, _scene_root):
			_record_status.text = session.last_error
	_update_recording()


func _on_plot_selection() -> void:
	var avatar := _plot_avatar.get_selected_id() if _plot_avatar.selected >= 0 else 0
	var part := maxi(0, _plot_part.selected)
	var quantity := maxi(0, _plot_quantity.selected)
	if avatar != sampler.avatar:
		csv.clear()
	sampler.select(avatar, part, quantity)
	_plot.unit = sampler.quantity_unit()
	_plot.caption = (
		"%s %s"
		% [_plot_part.get_item_text(part) if _plot_part.item_count > 0 else "", CalcSampler.QUANTITIES[quantity][0]]
	)
	_plot.queue_redraw()


func _on_export_pressed() -> void:
	if csv.get_frame_count() == 0:
		_export_status.text = (
			"No Calc frames yet: enable Calculation data broadcasting in Axis Studio. (Without a suit: a "
			+ "receiver with simulate on and simulator_packets = Binary BVH + Calc.)"
		)
		return
	_file_dialog.current_file = "calc_avatar%d.csv" % sampler.avatar
	_file_dialog.popup_file_dialog()


func _on_export_file_selected(path: String) -> void:
	var receiver := get_receiver()
	var skeleton := receiver.skeleton_kind if receiver != null else AxisMocapReceiver.SKELETON_AXIS_STUDIO
	var avatar_name := ""
	if receiver != null:
		for a: Dictionary in receiver.get_avatars():
			if int(a.get("index", -1)) == sampler.avatar:
				avatar_name = String(a.get("name", ""))
	var err := csv.write(path, skeleton, sampler.avatar, avatar_name)
	_export_status.text = (
		("Wrote %d frames to %s" % [csv.get_frame_count(), path])
		if err == OK
		else "Could not write %s: %s" % [path, error_string(err)]
	)


func _selected(option: OptionButton, nodes: Array[Node]) -> Node:
	var i := option.selected
	if option.disabled or i < 0 or i >= nodes.size() or not is_instance_valid(nodes[i]):
		return null
	return nodes[i]
