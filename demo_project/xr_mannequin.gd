@tool
extends Node3D
## A stick-figure mannequin driven only through Godot's XR body tracking: an XRNode3D following the
## performer's body tracker (the hips on the floor), a Skeleton3D with SkeletonProfileHumanoid's
## bones and reference rests, and an XRBodyModifier3D. No Axis-specific node touches it, so it shows
## that the published XRBodyTracker agrees with the AxisMocapModifier3D mannequins next to it.
##
## Everything below this node is generated in _ready and not saved with the scene.

const GENERATED := &"xr_mannequin_generated"

## The XRBodyTracker to follow: AxisMocapReceiver names it <xr_tracker_prefix>/<avatar name>.
@export var tracker_name := &"/axis/chr00":
	set(value):
		tracker_name = value
		if _node != null:
			_node.tracker = value
			_modifier.body_tracker = value
@export var color := Color(0.95, 0.85, 0.3)

var skeleton: Skeleton3D
var _node: XRNode3D
var _modifier: XRBodyModifier3D
## [bone, parent, MeshInstance3D]: one capsule from each parent joint to its child joint.
var _segments: Array = []


func _ready() -> void:
	build()


func build() -> void:
	for child in get_children():
		if child.has_meta(GENERATED):
			remove_child(child)
			child.queue_free()
	_segments.clear()
	_node = XRNode3D.new()
	_node.name = "XRNode3D"
	_node.tracker = tracker_name
	_node.set_meta(GENERATED, true)
	add_child(_node)

	var profile := SkeletonProfileHumanoid.new()
	skeleton = Skeleton3D.new()
	skeleton.name = "Skeleton3D"
	for i in profile.bone_size:
		skeleton.add_bone(profile.get_bone_name(i))
	for i in profile.bone_size:
		var parent := profile.get_bone_parent(i)
		if parent != &"":
			skeleton.set_bone_parent(i, skeleton.find_bone(parent))
		skeleton.set_bone_rest(i, profile.get_reference_pose(i))
	skeleton.reset_bone_poses()
	_node.add_child(skeleton)
	# Added after the bones exist: XRBodyModifier3D looks its bones up when it enters the tree.
	_modifier = XRBodyModifier3D.new()
	_modifier.name = "XRBodyModifier3D"
	_modifier.body_tracker = tracker_name
	skeleton.add_child(_modifier)

	var material := StandardMaterial3D.new()
	material.albedo_color = color
	material.roughness = 0.6
	var root := skeleton.find_bone("Root")
	for b in skeleton.get_bone_count():
		var p := skeleton.get_bone_parent(b)
		var bone_name := skeleton.get_bone_name(b)
		if p < 0 or p == root or bone_name.ends_with("Eye") or bone_name == "Jaw":
			continue
		var mesh := CapsuleMesh.new()
		mesh.radius = _radius(skeleton.get_bone_name(p))
		mesh.height = maxf(1.0, 2.0 * mesh.radius + 0.001)
		var instance := MeshInstance3D.new()
		instance.mesh = mesh
		instance.material_override = material
		skeleton.add_child(instance)
		_segments.append([b, p, instance])
	var head := MeshInstance3D.new()
	var sphere := SphereMesh.new()
	sphere.radius = 0.1
	sphere.height = 0.22
	head.mesh = sphere
	head.material_override = material
	skeleton.add_child(head)
	_segments.append([skeleton.find_bone("Head"), -1, head])
	# Bone poses are only final inside skeleton_updated (the skeleton restores them afterwards).
	skeleton.skeleton_updated.connect(_place_segments)
	_place_segments()


static func _radius(bone_name: String) -> float:
	for finger in ["Thumb", "Index", "Middle", "Ring", "Little"]:
		if bone_name.contains(finger):
			return 0.009
	if bone_name.ends_with("Hand"):
		return 0.012
	if bone_name in ["Hips", "Spine", "Chest", "UpperChest"]:
		return 0.1
	return 0.045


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
