@tool
extends VBoxContainer
## The bone-mapping table shown at the top of the inspector for a MocapSkeleton or an
## AxisMocapModifier3D. UI only: every change goes through MappingActions (undoable), and the
## logic (auto_map, validate, calibrate) is the C++ MocapSkeleton's.

const MappingActions := preload("res://addons/axis_mocap/editor/mapping_actions.gd")
const MappingModel := preload("res://addons/axis_mocap/editor/mapping_model.gd")

const COLOR_OK := Color(0.45, 0.85, 0.45)
const COLOR_PROBLEM := Color(1.0, 0.45, 0.4)
const COLOR_DUPLICATE := Color(1.0, 0.55, 0.3)
const COLOR_UNMAPPED := Color(0.7, 0.7, 0.7)

var actions: MappingActions
## The inspected object: a MocapSkeleton, or an AxisMocapModifier3D.
var target: Object
## Root of the edited scene, where skeletons, receivers and modifiers are looked up.
var scene_root: Node

var _skeleton: Skeleton3D
var _skeleton_candidates: Array[Node] = []
var _skeleton_option: OptionButton
var _preset_option: OptionButton
var _summary: Label
var _problems: VBoxContainer
var _calibration_state: Label
var _report: Label
var _table: VBoxContainer
var _row_options := {}  # Axis bone name -> OptionButton
var _row_labels := {}  # Axis bone name -> Label
var _target_names := PackedStringArray()
var _undo_signal_owner: Object
var _built_for: MocapSkeleton  # the one the widgets were made for


func setup(p_target: Object, p_undo_redo: Object, p_scene_root: Node) -> void:
	target = p_target
	scene_root = p_scene_root
	actions = MappingActions.new(p_undo_redo)
	if p_undo_redo != null and p_undo_redo.has_signal(&"version_changed"):
		_undo_signal_owner = p_undo_redo
		p_undo_redo.connect(&"version_changed", _on_history_changed)
	_build()


func _exit_tree() -> void:
	if _undo_signal_owner != null and _undo_signal_owner.is_connected(&"version_changed", _on_history_changed):
		_undo_signal_owner.disconnect(&"version_changed", _on_history_changed)


func get_mocap() -> MocapSkeleton:
	if target is MocapSkeleton:
		return target
	if target is AxisMocapModifier3D:
		return (target as AxisMocapModifier3D).mocap_skeleton
	return null


func get_modifier() -> AxisMocapModifier3D:
	if target is AxisMocapModifier3D:
		return target
	return MappingModel.find_modifier_for(get_mocap(), scene_root) if get_mocap() != null else null


func _build() -> void:
	for child in get_children():
		child.queue_free()
	_row_options.clear()
	_row_labels.clear()

	var title := Label.new()
	title.text = "Axis Mocap bone mapping"
	title.add_theme_font_size_override(&"font_size", 15)
	add_child(title)

	var mocap := get_mocap()
	_built_for = mocap
	_table = null
	if mocap == null:
		var hint := Label.new()
		hint.text = "This modifier has no MocapSkeleton yet."
		add_child(hint)
		var create := Button.new()
		create.text = "Create MocapSkeleton and auto-map"
		create.pressed.connect(_on_create_mocap)
		add_child(create)
		return

	var skel_row := HBoxContainer.new()
	var skel_label := Label.new()
	skel_label.text = "Target skeleton"
	skel_row.add_child(skel_label)
	_skeleton_option = OptionButton.new()
	_skeleton_option.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	_skeleton_option.item_selected.connect(_on_skeleton_selected)
	skel_row.add_child(_skeleton_option)
	add_child(skel_row)
	_fill_skeleton_choices()

	var map_row := HBoxContainer.new()
	_preset_option = OptionButton.new()
	_preset_option.tooltip_text = "Naming convention of the target rig (auto-detect guesses it)."
	var presets: PackedStringArray = MocapSkeleton.get_preset_names()
	for i in presets.size():
		_preset_option.add_item(presets[i], i)
	_preset_option.size_flags_horizontal = Control.SIZE_EXPAND_FILL
	map_row.add_child(_preset_option)
	var auto := Button.new()
	auto.text = "Auto-map"
	auto.tooltip_text = "Map the Axis bones onto the target skeleton by name (undoable)."
	auto.pressed.connect(_on_auto_map)
	map_row.add_child(auto)
	var clear := Button.new()
	clear.text = "Clear"
	clear.pressed.connect(_on_clear)
	map_row.add_child(clear)
	add_child(map_row)

	var cal_row := HBoxContainer.new()
	var calibrate := Button.new()
	calibrate.text = "Calibrate (performer in T-pose)"
	calibrate.tooltip_text = (
		"The performer stands in a T-pose and the rig shows its reference " + "pose; both become the reference."
	)
	calibrate.pressed.connect(_on_calibrate)
	cal_row.add_child(calibrate)
	var rig_pose := Button.new()
	rig_pose.text = "Rig pose as reference"
	rig_pose.tooltip_text = (
		"The rig's current pose (e.g. an A-pose rig posed into a T-pose) becomes its "
		+ "reference; the performer's stays the Axis T-pose."
	)
	rig_pose.pressed.connect(_on_rig_pose_reference)
	cal_row.add_child(rig_pose)
	var clear_cal := Button.new()
	clear_cal.text = "Reset"
	clear_cal.tooltip_text = "Forget the calibration (use the rig's rest as the T-pose reference)."
	clear_cal.pressed.connect(_on_clear_calibration)
	cal_row.add_child(clear_cal)
	_calibration_state = Label.new()
	cal_row.add_child(_calibration_state)
	add_child(cal_row)

	_report = Label.new()
	_report.autowrap_mode = TextServer.AUTOWRAP_WORD_SMART
	_report.visible = false
	add_child(_report)
	_summary = Label.new()
	add_child(_summary)
	_problems = VBoxContainer.new()
	add_child(_problems)

	_table = VBoxContainer.new()
	add_child(_table)
	_build_table()
	refresh()


func _fill_skeleton_choices() -> void:
	_skeleton_option.clear()
	_skeleton_candidates.clear()
	var modifier := get_modifier()
	var preferred: Skeleton3D = null
	if modifier != null:
		preferred = (modifier as SkeletonModifier3D).get_skeleton()
	if preferred == null:
		preferred = MappingModel.find_skeleton_for(get_mocap(), scene_root)
	_skeleton_candidates = MappingModel.nodes_of_class(scene_root, "Skeleton3D")
	if preferred != null and not _skeleton_candidates.has(preferred):
		_skeleton_candidates.push_front(preferred)
	for i in _skeleton_candidates.size():
		var node := _skeleton_candidates[i]
		var label := String(node.name)
		if scene_root != null and scene_root.is_ancestor_of(node):
			label = String(scene_root.get_path_to(node))
		_skeleton_option.add_item(label, i)
	if _skeleton_candidates.is_empty():
		_skeleton_option.add_item("(no Skeleton3D in the edited scene)", 0)
		_skeleton_option.disabled = true
		_skeleton = null
		return
	var index := maxi(0, _skeleton_candidates.find(preferred))
	_skeleton_option.select(index)
	_skeleton = _skeleton_candidates[index] as Skeleton3D
	# A modifier always drives its parent skeleton; picking another would only confuse.
	_skeleton_option.disabled = modifier != null and target == modifier


func _build_table() -> void:
	for child in _table.get_children():
		child.queue_free()
	_row_options.clear()
	_row_labels.clear()
	_target_names = MappingModel.target_bone_names(_skeleton)
	for group: Array in MappingModel.axis_bone_groups(MappingModel.stream_kind(get_mocap(), scene_root)):
		var names: PackedStringArray = group[1]
		var fold := Button.new()
		fold.toggle_mode = true
		fold.button_pressed = group[0] == "Body"
		fold.alignment = HORIZONTAL_ALIGNMENT_LEFT
		fold.flat = true
		_table.add_child(fold)
		var grid := GridContainer.new()
		grid.columns = 2
		grid.visible = fold.button_pressed
		_table.add_child(grid)
		fold.toggled.connect(func(on: bool) -> void: grid.visible = on)
		fold.set_meta(&"group", group)
		for axis_bone in names:
			var label := Label.new()
			label.text = axis_bone
			label.custom_minimum_size.x = 150
			grid.add_child(label)
			var option := OptionButton.new()
			option.size_flags_horizontal = Control.SIZE_EXPAND_FILL
			option.fit_to_longest_item = false
			option.add_item(MappingModel.NONE_LABEL, 0)
			for i in _target_names.size():
				option.add_item(_target_names[i], i + 1)
			option.item_selected.connect(_on_row_selected.bind(axis_bone))
			grid.add_child(option)
			_row_options[axis_bone] = option
			_row_labels[axis_bone] = label


## Re-reads the resource into the widgets (after any edit, undo or redo).
func refresh() -> void:
	var mocap := get_mocap()
	if mocap != _built_for:
		# An undo or redo swapped the modifier's MocapSkeleton.
		_build()
		return
	if mocap == null or _table == null:
		return
	var map: Dictionary = mocap.bone_map
	var dups := MappingModel.duplicate_targets(mocap)
	for axis_bone: String in _row_options:
		var option: OptionButton = _row_options[axis_bone]
		var label: Label = _row_labels[axis_bone]
		var mapped := String(map.get(axis_bone, ""))
		while option.item_count > _target_names.size() + 1:
			option.remove_item(option.item_count - 1)
		var index := _target_names.find(mapped) + 1 if not mapped.is_empty() else 0
		if not mapped.is_empty() and index == 0:
			# Mapped to a bone this skeleton lacks: show the name anyway so it is not lost silently.
			option.add_item("%s (missing)" % mapped, option.item_count)
			index = option.item_count - 1
		option.select(index)
		var color := COLOR_UNMAPPED if mapped.is_empty() else Color.WHITE
		if dups.has(mapped) or index >= _target_names.size() + 1:
			color = COLOR_DUPLICATE
		label.add_theme_color_override(&"font_color", color)
	for fold_node in _table.get_children():
		if fold_node is Button:
			var group: Array = fold_node.get_meta(&"group")
			var n := 0
			for b in group[1] as PackedStringArray:
				if not String(map.get(b, "")).is_empty():
					n += 1
			fold_node.text = "%s  (%d / %d mapped)" % [group[0], n, (group[1] as PackedStringArray).size()]

	var s := MappingModel.summary(mocap)
	_summary.text = "%d of %d Axis bones mapped" % [s.mapped, s.total]
	for child in _problems.get_children():
		child.queue_free()
	var problems := MappingModel.problems(mocap, _skeleton, MappingModel.stream_kind(mocap, scene_root))
	if problems.is_empty():
		_add_problem_line("Mapping is valid.", COLOR_OK)
	for p in problems:
		_add_problem_line("• " + p, COLOR_PROBLEM)
	var calibrated := mocap.is_calibrated()
	_calibration_state.text = "calibrated" if calibrated else "not calibrated (rest = T-pose)"


func _add_problem_line(text: String, color: Color) -> void:
	var line := Label.new()
	line.text = text
	line.autowrap_mode = TextServer.AUTOWRAP_WORD_SMART
	line.add_theme_color_override(&"font_color", color)
	_problems.add_child(line)


func _show_report(text: String) -> void:
	_report.text = text
	_report.visible = not text.is_empty()


func _on_history_changed() -> void:
	if is_inside_tree():
		refresh()


func _on_skeleton_selected(index: int) -> void:
	if index >= 0 and index < _skeleton_candidates.size():
		_skeleton = _skeleton_candidates[index] as Skeleton3D
		_build_table()
		refresh()


func _on_row_selected(index: int, axis_bone: String) -> void:
	var bone := "" if index <= 0 or index > _target_names.size() else _target_names[index - 1]
	actions.set_target_bone(get_mocap(), axis_bone, bone)
	refresh()


func _on_auto_map() -> void:
	if _skeleton == null:
		_show_report("Auto-map needs a target Skeleton3D.")
		return
	var report := actions.apply_auto_map(
		get_mocap(), _skeleton, _preset_option.get_selected_id(), MappingModel.stream_kind(get_mocap(), scene_root)
	)
	_show_report(MappingModel.describe_auto_map(report))
	refresh()


func _on_clear() -> void:
	actions.clear_mapping(get_mocap())
	_show_report("")
	refresh()


func _on_calibrate() -> void:
	var modifier := get_modifier()
	var receiver: AxisMocapReceiver = null
	var avatar := 0
	if modifier != null:
		receiver = modifier.get_node_or_null(modifier.receiver) as AxisMocapReceiver
		avatar = modifier.avatar_index
	else:
		var receivers := MappingModel.nodes_of_class(scene_root, "AxisMocapReceiver")
		receiver = receivers[0] as AxisMocapReceiver if not receivers.is_empty() else null
	if receiver == null:
		_show_report("Calibration needs a running AxisMocapReceiver (live data or the simulator).")
		return
	var ok := actions.calibrate(get_mocap(), modifier, receiver, avatar, _skeleton)
	_show_report(
		(
			"Calibrated: the current pose is the T-pose reference."
			if ok
			else "Calibration failed: no frame from the performer yet. Is the receiver connected?"
		)
	)
	refresh()


func _on_rig_pose_reference() -> void:
	var ok := actions.calibrate_reference_pose(get_mocap(), _skeleton)
	_show_report(
		(
			"The rig's current pose is now its reference."
			if ok
			else "Could not use the rig pose (is a target skeleton chosen?)."
		)
	)
	refresh()


func _on_clear_calibration() -> void:
	actions.clear_calibration(get_mocap())
	refresh()


func _on_create_mocap() -> void:
	var modifier := target as AxisMocapModifier3D
	var mocap := MocapSkeleton.new()
	var skeleton := modifier.get_skeleton()
	if skeleton != null:
		mocap.auto_map(skeleton, 0)
	actions.set_property(modifier, &"mocap_skeleton", mocap, "Axis Mocap: create MocapSkeleton")
	_build()
