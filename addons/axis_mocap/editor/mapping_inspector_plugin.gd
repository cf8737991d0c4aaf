@tool
extends EditorInspectorPlugin
## Puts the bone-mapping table at the top of the inspector of MocapSkeleton and
## AxisMocapModifier3D.

const MappingEditor := preload("res://addons/axis_mocap/editor/mapping_editor.gd")

var undo_redo: EditorUndoRedoManager


func _init(p_undo_redo: EditorUndoRedoManager) -> void:
	undo_redo = p_undo_redo


func _can_handle(object: Object) -> bool:
	if object == null:
		return false
	if object is AxisMocapModifier3D:
		return true
	if object is MocapSkeleton:
		# Inside a modifier's inspector the modifier already shows the table; do not repeat it in
		# the expanded sub-resource.
		var edited := EditorInterface.get_inspector().get_edited_object() as AxisMocapModifier3D
		return not (edited != null and edited.mocap_skeleton == object)
	return false


func _parse_begin(object: Object) -> void:
	var editor := MappingEditor.new()
	editor.setup(object, undo_redo, EditorInterface.get_edited_scene_root())
	add_custom_control(editor)
