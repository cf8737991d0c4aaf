@tool
extends RefCounted
## Undoable edits of a MocapSkeleton's mapping and calibration.
##
## The logic (auto-map, calibrate) lives in the C++ MocapSkeleton; this class only wraps each call
## in one undo step. Every edit is recorded as a before/after snapshot of a whole property, so the
## same code works with the editor's EditorUndoRedoManager and with a plain UndoRedo (headless
## tests): both share create_action / add_do_property / add_undo_property / commit_action.

## Property names for the undo history (add_do_property takes names).
const BONE_MAP := &"bone_map"
const CALIBRATION := &"calibration"

## EditorUndoRedoManager in the editor, UndoRedo in tests.
var undo_redo: Object


func _init(p_undo_redo: Object) -> void:
	undo_redo = p_undo_redo


## Runs MocapSkeleton.auto_map for a stream of skeleton `kind` (the receiver's; -1 keeps the kind
## the map was made for) and records the change as one undo step.
## Returns auto_map's report ({mapped, unmapped_axis, unmapped_target, scores}).
func apply_auto_map(mocap: MocapSkeleton, skeleton: Skeleton3D, preset: int = 0, kind: int = -1) -> Dictionary:
	var before: Dictionary = _detach_map(mocap)
	if kind >= 0:
		mocap.source_skeleton = kind  # the names auto_map writes are that kind's
	var report: Dictionary = mocap.auto_map(skeleton, preset)
	var after: Dictionary = _map_of(mocap)
	_commit_map(mocap, "Axis Mocap: auto-map bones", before, after)
	return report


## Maps one Axis bone to a target bone; an empty target removes the entry.
func set_target_bone(mocap: MocapSkeleton, axis_bone: String, target_bone: String) -> void:
	var before: Dictionary = _map_of(mocap)
	var after: Dictionary = before.duplicate()
	if target_bone.is_empty():
		after.erase(axis_bone)
	else:
		after[axis_bone] = target_bone
	_commit_map(mocap, "Axis Mocap: map %s" % axis_bone, before, after)


func clear_mapping(mocap: MocapSkeleton) -> void:
	var before: Dictionary = _detach_map(mocap)
	mocap.clear_mapping()
	var after: Dictionary = _map_of(mocap)
	_commit_map(mocap, "Axis Mocap: clear mapping", before, after)


## Captures the performer's current pose as the T-pose reference, through the modifier when there
## is one (it knows its receiver, avatar and skeleton), otherwise through MocapSkeleton.calibrate.
## Returns false (and leaves no undo step) when the C++ side could not calibrate, e.g. no frame yet.
func calibrate(
	mocap: MocapSkeleton, modifier: AxisMocapModifier3D, receiver: AxisMocapReceiver, avatar: int, skeleton: Skeleton3D
) -> bool:
	var before: PackedFloat32Array = _calibration_of(mocap)
	var ok := false
	if modifier != null:
		ok = modifier.calibrate()
	elif receiver != null and skeleton != null:
		ok = mocap.calibrate(receiver, avatar, skeleton)
	if not ok:
		mocap.calibration = before
		return false
	var after: PackedFloat32Array = _calibration_of(mocap)
	_commit_property(mocap, CALIBRATION, "Axis Mocap: calibrate (T-pose)", before, after)
	return true


## The rig's current pose becomes its reference and the performer's stays the default Axis
## T-pose (MocapSkeleton.calibrate_reference_pose): for A-pose rigs posed into a T-pose, no
## performer needed.
func calibrate_reference_pose(mocap: MocapSkeleton, skeleton: Skeleton3D) -> bool:
	var before: PackedFloat32Array = _calibration_of(mocap)
	if skeleton == null or not mocap.calibrate_reference_pose(skeleton):
		mocap.calibration = before
		return false
	var after: PackedFloat32Array = _calibration_of(mocap)
	_commit_property(mocap, CALIBRATION, "Axis Mocap: rig pose as reference", before, after)
	return true


func clear_calibration(mocap: MocapSkeleton) -> void:
	var before: PackedFloat32Array = _calibration_of(mocap)
	_commit_property(mocap, CALIBRATION, "Axis Mocap: clear calibration", before, PackedFloat32Array())


## Sets any property of a node or resource in one undo step (the dock uses it for `simulate`).
func set_property(object: Object, property: StringName, value: Variant, action_name: String) -> void:
	_commit_property(object, property, action_name, object.get(property), value)


static func _map_of(mocap: MocapSkeleton) -> Dictionary:
	# A copy, because the C++ getter may hand out the very Dictionary that auto_map then mutates.
	return mocap.bone_map.duplicate()


## The resource's map as a copy, after giving the resource a fresh copy of its own: C++ mutators such
## as clear_mapping() change the Dictionary in place, and the one the resource holds may be the
## very object stored in an earlier undo step.
static func _detach_map(mocap: MocapSkeleton) -> Dictionary:
	var before := _map_of(mocap)
	mocap.bone_map = before.duplicate()
	return before


static func _calibration_of(mocap: MocapSkeleton) -> PackedFloat32Array:
	return mocap.calibration.duplicate()


func _commit_map(mocap: MocapSkeleton, action_name: String, before: Dictionary, after: Dictionary) -> void:
	_commit_property(mocap, BONE_MAP, action_name, before, after)


func _commit_property(
	object: Object, property: StringName, action_name: String, before: Variant, after: Variant
) -> void:
	# The C++ call already changed the object; put the old value back so that the undo system's
	# "do" is what applies the new one, and undo has a true starting point.
	object.set(property, before)
	undo_redo.create_action(action_name)
	undo_redo.add_do_property(object, property, after)
	undo_redo.add_undo_property(object, property, before)
	undo_redo.commit_action()
