@tool
extends EditorPlugin
## Axis Mocap editor plugin: the bone-mapping inspector and the "Axis Mocap" bottom panel.
##
## Live preview needs nothing here: AxisMocapReceiver and AxisMocapModifier3D run in the editor
## by themselves and stop when their scene closes (they leave the tree). The plugin only keeps the
## dock pointed at the open scene, and stops an editor recording before its scene goes away.

const REQUIRED_CLASSES: Array[StringName] = [
	&"AxisMocapReceiver", &"MocapSkeleton", &"AxisMocapModifier3D", &"AxisMocapRecorder"
]

var _inspector_plugin: EditorInspectorPlugin
## The humanoid tables a file carries, kept on the imported skeleton for auto-map (VRM humanBones
## through a glTF document extension, the import dock's BoneMap through a post-import plugin).
var _vrm_import: GLTFDocumentExtension
var _bone_map_import: EditorScenePostImportPlugin
var _dock: Control
var _dock_button: Button
var _scene_root_id := -1  # instance id of the scene root the dock shows; 0 for none


func _enter_tree() -> void:
	for c in REQUIRED_CLASSES:
		if not ClassDB.class_exists(c):
			const MISSING := (
				"Axis Mocap: the GDExtension is not loaded (class %s is missing). Build it into "
				+ "addons/axis_mocap/bin/ (see docs/user_guide.md)."
			)
			push_warning(MISSING % c)
			return
	# Loaded here rather than preloaded so that a missing extension gives the warning above and
	# not parse errors about unknown classes.
	_vrm_import = load("res://addons/axis_mocap/editor/vrm_humanoid_import.gd").new()
	GLTFDocument.register_gltf_document_extension(_vrm_import)
	_bone_map_import = load("res://addons/axis_mocap/editor/bone_map_import.gd").new()
	add_scene_post_import_plugin(_bone_map_import)
	_inspector_plugin = load("res://addons/axis_mocap/editor/mapping_inspector_plugin.gd").new(get_undo_redo())
	add_inspector_plugin(_inspector_plugin)
	_dock = (load("res://addons/axis_mocap/editor/mocap_dock.tscn") as PackedScene).instantiate()
	_dock.undo_redo = get_undo_redo()
	_dock_button = add_control_to_bottom_panel(_dock, "Axis Mocap")
	_follow_edited_scene()
	print_verbose("Axis Mocap: editor plugin ready")


func _exit_tree() -> void:
	if _vrm_import != null:
		GLTFDocument.unregister_gltf_document_extension(_vrm_import)
		_vrm_import = null
	if _bone_map_import != null:
		remove_scene_post_import_plugin(_bone_map_import)
		_bone_map_import = null
	if _inspector_plugin != null:
		remove_inspector_plugin(_inspector_plugin)
		_inspector_plugin = null
	if _dock != null:
		remove_control_from_bottom_panel(_dock)
		_dock.queue_free()
		_dock = null


# Polled rather than taken from scene_changed: that signal is not emitted for every way a scene
# becomes the edited one (e.g. a scene opened from the command line), and a missed change would
# leave the panel on freed nodes.
func _process(_delta: float) -> void:
	if _dock != null:
		_follow_edited_scene()


func _follow_edited_scene() -> void:
	var root := EditorInterface.get_edited_scene_root()
	var id := root.get_instance_id() if root != null else 0
	if id != _scene_root_id:
		_scene_root_id = id
		_dock.set_scene_root(root)
