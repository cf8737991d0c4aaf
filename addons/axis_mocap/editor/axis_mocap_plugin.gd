@tool
extends EditorPlugin
## Axis Mocap editor plugin: the bone-mapping inspector and the "Axis Mocap" bottom panel.
##
## Live preview needs nothing here: AxisMocapReceiver and AxisMocapModifier3D run in the editor
## by themselves and stop when their scene closes (they leave the tree). The plugin only keeps the
## dock pointed at the open scene, and stops an editor recording before its scene goes away.

const REQUIRED_CLASSES: Array[StringName] = [&"AxisMocapReceiver", &"MocapSkeleton", &"AxisMocapModifier3D", &"AxisMocapRecorder"]

var _inspector_plugin: EditorInspectorPlugin
var _dock: Control
var _dock_button: Button


func _enter_tree() -> void:
	for c in REQUIRED_CLASSES:
		if not ClassDB.class_exists(c):
			push_warning("Axis Mocap: the GDExtension is not loaded (class %s is missing). Build it into addons/axis_mocap/bin/ (see docs/user_guide.md)." % c)
			return
	# Loaded here rather than preloaded so that a missing extension gives the warning above and
	# not parse errors about unknown classes.
	_inspector_plugin = load("res://addons/axis_mocap/editor/mapping_inspector_plugin.gd").new(get_undo_redo())
	add_inspector_plugin(_inspector_plugin)
	_dock = load("res://addons/axis_mocap/editor/mocap_dock.gd").new()
	_dock.set(&"undo_redo", get_undo_redo())
	_dock_button = add_control_to_bottom_panel(_dock, "Axis Mocap")
	scene_changed.connect(_on_scene_changed)
	scene_closed.connect(_on_scene_closed)
	_dock.set_scene_root(EditorInterface.get_edited_scene_root())
	print_verbose("Axis Mocap: editor plugin ready")


func _exit_tree() -> void:
	if scene_changed.is_connected(_on_scene_changed):
		scene_changed.disconnect(_on_scene_changed)
	if scene_closed.is_connected(_on_scene_closed):
		scene_closed.disconnect(_on_scene_closed)
	if _inspector_plugin != null:
		remove_inspector_plugin(_inspector_plugin)
		_inspector_plugin = null
	if _dock != null:
		remove_control_from_bottom_panel(_dock)
		_dock.queue_free()
		_dock = null


func _on_scene_changed(root: Node) -> void:
	_dock.set_scene_root(root)


func _on_scene_closed(_path: String) -> void:
	_dock.set_scene_root(EditorInterface.get_edited_scene_root())
