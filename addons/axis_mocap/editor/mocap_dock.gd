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
const CalcStream := preload("res://addons/axis_mocap/editor/calc_stream.gd")
const AxisStudioRow := preload("res://addons/axis_mocap/editor/axis_studio_row.gd")

const STATS_INTERVAL := 0.25
const COLOR_OK := Color(0.45, 0.85, 0.45)
const COLOR_WAIT := Color(1.0, 0.8, 0.35)
const COLOR_OFF := Color(0.7, 0.7, 0.7)
const COLOR_REC := Color(1.0, 0.35, 0.3)

var undo_redo: EditorUndoRedoManager
var session := TakeSession.new()
var sampler := CalcSampler.new()
## Every Calc frame of the plotted avatar, for the plot and for Export CSV (written by the C++
## writer of `axis-mocap csv`).
var calc := CalcStream.new()

var _scene_root: Node
var _receivers: Array[Node] = []
var _modifiers: Array[Node] = []
var _players: Array[Node] = []
var _stats_timer := 0.0
var _avatar_ids := PackedInt32Array()

@onready var _receiver_option: OptionButton = %ReceiverOption
@onready var _status: Label = %Status
@onready var _connect_button: Button = %ConnectButton
@onready var _simulate_check: CheckButton = %SimulateCheck
@onready var _avatar_tree: Tree = %AvatarTree
@onready var _modifier_option: OptionButton = %ModifierOption
@onready var _player_option: OptionButton = %PlayerOption
@onready var _take_edit: LineEdit = %TakeEdit
@onready var _library_edit: LineEdit = %LibraryEdit
@onready var _bvh_check: CheckBox = %BvhCheck
@onready var _record_button: Button = %RecordButton
@onready var _play_button: Button = %PlayButton
@onready var _record_status: Label = %RecordStatus
@onready var _plot_avatar: OptionButton = %PlotAvatar
@onready var _plot_part: OptionButton = %PlotPart
@onready var _plot_quantity: OptionButton = %PlotQuantity
@onready var _plot: CalcPlot = %Plot
@onready var _export_button: Button = %ExportButton
@onready var _export_status: Label = %ExportStatus
@onready var _file_dialog: EditorFileDialog = %FileDialog
@onready var _axis_studio_row: AxisStudioRow = %AxisStudioRow


# The layout is mocap_dock.tscn (the plugin instances it); what is wired or filled here depends on
# code: the handlers, the Calc quantities, the plot's buffer.
func _ready() -> void:
	session.take_finished.connect(_on_take_finished)
	session.take_failed.connect(_on_take_failed)
	_receiver_option.item_selected.connect(_on_receiver_selected)
	(%RescanButton as Button).pressed.connect(refresh_scene)
	_simulate_check.toggled.connect(_on_simulate_toggled)
	_connect_button.pressed.connect(_on_connect_pressed)
	# Fixed columns as wide as their title or their widest value (a 120 Hz avatar's "120.0" was
	# clipped to "1" at the title's width), whatever the editor's font and scale.
	var font := _avatar_tree.get_theme_font(&"font")
	var font_size := _avatar_tree.get_theme_font_size(&"font_size")
	# "fps" is the motion (BVH) rate and "Calc fps" the Calc rate: Axis Studio sends both for one
	# avatar, and a 60 Hz avatar is 60 fps, not 120.
	var titles: Array[String] = ["#", "Avatar", "fps", "Calc fps", "latency ms", "missing"]
	var widest: Array[String] = ["00", "", "000.0", "000.0", "000.0", "00000"]
	_avatar_tree.columns = titles.size()
	for c in titles.size():
		_avatar_tree.set_column_title(c, titles[c])
		_avatar_tree.set_column_expand(c, c == 1)
		if c != 1:
			var width := maxf(
				font.get_string_size(titles[c], HORIZONTAL_ALIGNMENT_LEFT, -1, font_size).x,
				font.get_string_size(widest[c], HORIZONTAL_ALIGNMENT_LEFT, -1, font_size).x
			)
			_avatar_tree.set_column_custom_minimum_width(c, ceili(width) + 16)
	_bvh_check.toggled.connect(func(on: bool) -> void: session.export_bvh = on)
	_record_button.pressed.connect(_on_record_pressed)
	_play_button.pressed.connect(_on_play_pressed)
	_plot_avatar.item_selected.connect(func(_i: int) -> void: _on_plot_selection())
	_plot_part.item_selected.connect(func(_i: int) -> void: _on_plot_selection())
	for i in CalcSampler.QUANTITIES.size():
		_plot_quantity.add_item(CalcSampler.QUANTITIES[i][0], i)
	_plot_quantity.item_selected.connect(func(_i: int) -> void: _on_plot_selection())
	_export_button.pressed.connect(_on_export_pressed)
	_plot.buffer = sampler.buffer
	_file_dialog.file_selected.connect(_on_export_file_selected)
	refresh_scene()  # the plugin may have handed over the scene before the panel entered the tree


func _exit_tree() -> void:
	if session.is_recording():
		session.stop()
	session.finish_all()  # the panel is going: the takes on their way are written now
	session.stop_playback()


## Called by the plugin when the edited scene changes (and at start).
func set_scene_root(root: Node) -> void:
	if session.is_recording() and root != _scene_root:
		# The recorded nodes are going away with the old scene: save what there is.
		session.stop()
	session.stop_playback()
	_scene_root = root
	if is_node_ready():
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


# --- live update ---------------------------------------------------------------------------------


func _process(delta: float) -> void:
	if not is_visible_in_tree():
		calc.close()  # a hidden panel plots and exports nothing (its taps would only overflow)
		return
	var receiver := get_receiver()
	if receiver != null and receiver.is_inside_tree():
		# Every frame since the last redraw, however slow the redraw, at its receive time.
		calc.follow(receiver, sampler.avatar)
		var plotted := false
		for frame in calc.pump():
			plotted = sampler.sample_frame(frame, frame["time"]) or plotted
		if plotted:
			_plot.queue_redraw()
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
		var calc_fps := float(a.get("calc_fps", 0.0))
		item.set_text(2, "%.1f" % float(a.get("fps", 0.0)))
		item.set_text(3, "%.1f" % calc_fps if calc_fps > 0.0 else "-")
		item.set_text(4, "%.1f" % float(a.get("latency_ms", 0.0)))
		item.set_text(5, str(a.get("frames_missing", 0)))
		var tip := _stream_tooltip(a)
		for c in _avatar_tree.columns:
			item.set_tooltip_text(c, tip)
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


## Both streams of an avatar: "BVH 60.0 fps, 0 missing, jitter 0.40 ms" and the same for Calc.
static func _stream_tooltip(a: Dictionary) -> String:
	var lines := PackedStringArray()
	for kind: Array in [["BVH", ""], ["Calc", "calc_"]]:
		(
			lines
			. append(
				(
					"%s %.1f fps, %d missing, jitter %.2f ms"
					% [
						kind[0],
						float(a.get(kind[1] + "fps", 0.0)),
						int(a.get(kind[1] + "frames_missing", 0)),
						float(a.get(kind[1] + "jitter_ms", 0.0)),
					]
				)
			)
		)
	return "\n".join(lines)


func _update_recording() -> void:
	if session.is_recording():
		_record_button.text = "■ Stop"
		_record_status.text = "● REC %s: %d frames" % [session.take_name, session.recorded_frames()]
		_record_status.add_theme_color_override(&"font_color", COLOR_REC)
	else:
		_record_button.text = "● Record"
		if session.is_finishing():
			# A stopped take still being written: its progress, until take_finished says where.
			_record_status.text = session.finishing_status()
			_record_status.add_theme_color_override(&"font_color", COLOR_WAIT)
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
		var stopped := session.stop()
		_axis_studio_row.editor_recording_changed(false, "")
		if not stopped:
			_record_status.text = session.last_error
		_update_recording()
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


func _on_take_failed(take_name: String, reason: String) -> void:
	_record_status.text = "%s was not saved: %s" % [take_name, reason]
	_record_status.add_theme_color_override(&"font_color", COLOR_WAIT)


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
	sampler.select(avatar, part, quantity)
	_plot.unit = sampler.quantity_unit()
	_plot.caption = (
		"%s %s"
		% [_plot_part.get_item_text(part) if _plot_part.item_count > 0 else "", CalcSampler.QUANTITIES[quantity][0]]
	)
	_plot.queue_redraw()


func _on_export_pressed() -> void:
	if calc.frame_count() == 0:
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
	var err := calc.write(path, skeleton, avatar_name)
	var lost := calc.lost()
	_export_status.text = (
		(
			"Wrote %d frames to %s%s"
			% [
				calc.frame_count(),
				path,
				" (%d frames lost: the panel was not redrawn for too long)" % lost if lost > 0 else ""
			]
		)
		if err == OK
		else "Could not write %s: %s" % [path, error_string(err)]
	)


func _selected(option: OptionButton, nodes: Array[Node]) -> Node:
	var i := option.selected
	if option.disabled or i < 0 or i >= nodes.size() or not is_instance_valid(nodes[i]):
		return null
	return nodes[i]
