@tool
extends Node3D
## A stick-figure mannequin driven only through Godot's XR body tracking: an XRNode3D following the
## performer's body tracker (the hips on the floor), a Skeleton3D with SkeletonProfileHumanoid's
## bones and reference rests, and an XRBodyModifier3D. No Axis-specific node touches it, so it shows
## that the published XRBodyTracker agrees with the AxisMocapModifier3D mannequins next to it.
##
## The nodes are saved in xr_mannequin.tscn (made by res://tools/build_xr_mannequin.gd); this
## script follows `tracker_name` and keeps each capsule between its two joints.

## Metadata of each capsule: the bone whose joint it ends at, and the bone whose joint it starts
## at ("" for the head's sphere, which sits on its bone).
const SEGMENT_BONE := &"segment_bone"
const SEGMENT_PARENT := &"segment_parent"

## The XRBodyTracker to follow: AxisMocapReceiver names it <xr_tracker_prefix>/<avatar name>.
@export var tracker_name := &"/axis/chr00":
	set(value):
		tracker_name = value
		if is_node_ready():
			_follow_tracker()

## [bone, parent bone or -1, MeshInstance3D]
var _segments: Array = []

@onready var skeleton: Skeleton3D = %Skeleton3D
@onready var _node: XRNode3D = %XRNode3D
@onready var _modifier: XRBodyModifier3D = %XRBodyModifier3D


func _ready() -> void:
	_follow_tracker()
	for child in skeleton.get_children():
		if child is MeshInstance3D and child.has_meta(SEGMENT_BONE):
			var bone := skeleton.find_bone(child.get_meta(SEGMENT_BONE))
			var parent := skeleton.find_bone(child.get_meta(SEGMENT_PARENT, ""))
			_segments.append([bone, parent, child])
	# Bone poses are only final inside skeleton_updated (the skeleton restores them afterwards).
	skeleton.skeleton_updated.connect(_place_segments)
	_place_segments()


func _follow_tracker() -> void:
	_node.tracker = tracker_name
	_modifier.body_tracker = tracker_name


## Each capsule spans its two joints wherever the tracker puts them (XRBodyModifier3D moves the
## joints to the performer's proportions).
func _place_segments() -> void:
	for segment: Array in _segments:
		var instance: MeshInstance3D = segment[2]
		var pose := skeleton.get_bone_global_pose(segment[0])
		if segment[1] < 0:
			instance.transform = Transform3D(pose.basis.orthonormalized(), pose * Vector3(0, 0.1, 0))
			continue
		var a := skeleton.get_bone_global_pose(segment[1]).origin
		var b := pose.origin
		# A unit-height capsule stretched along +Y: no mesh rebuild per frame.
		var length := maxf(a.distance_to(b), 0.001)
		var basis := _basis_along(b - a)
		instance.transform = Transform3D(Basis(basis.x, basis.y * length, basis.z), (a + b) * 0.5)


static func _basis_along(dir: Vector3) -> Basis:
	var y := dir.normalized()
	var ref := Vector3.BACK if absf(y.z) < 0.95 else Vector3.UP
	var z := (ref - y * ref.dot(y)).normalized()
	return Basis(y.cross(z), y, z)
