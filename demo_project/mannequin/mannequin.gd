@tool
extends Node3D
## A capsule mannequin on a SkeletonProfileHumanoid-named Skeleton3D, built in code (so the demo
## ships no third-party art), driven by an AxisMocapModifier3D.
##
## The rest pose is a T-pose or an A-pose, and the bone axes either follow Godot's humanoid
## convention (+Y from joint to child) or point +X along the bone with a roll, like many DCC
## exports. Retargeting measures world-space deltas, so both rigs follow the same performer.
##
## Everything below this node is generated and not saved with the scene; only `mocap_skeleton`
## (the mapping resource) is.

enum RestPose { T_POSE, A_POSE }
enum BoneAxes { Y_ALONG_BONE, X_ALONG_BONE_ROLLED }

const A_POSE_ARM_DEGREES := 45.0
const GENERATED := &"mannequin_generated"

@export var rest_pose: RestPose = RestPose.T_POSE:
	set(value):
		rest_pose = value
		_rebuild_if_ready()
@export var bone_axes: BoneAxes = BoneAxes.Y_ALONG_BONE:
	set(value):
		bone_axes = value
		_rebuild_if_ready()
@export var color := Color(0.85, 0.55, 0.3):
	set(value):
		color = value
		if _material != null:
			_material.albedo_color = value
## The AxisMocapReceiver (relative to this node).
@export var receiver_path: NodePath
@export var avatar_index := 0:
	set(value):
		avatar_index = value
		if modifier != null:
			modifier.set(&"avatar_index", value)
## The mapping; auto-mapped onto the generated skeleton when empty.
@export var mocap_skeleton: MocapSkeleton

var skeleton: Skeleton3D
var modifier: SkeletonModifier3D
var _material: StandardMaterial3D
## Bone name -> global transform of the T-pose in this rig's bone axes (the calibration target).
var t_pose_globals := {}


func _ready() -> void:
	build()


func _rebuild_if_ready() -> void:
	if is_node_ready():
		build()


## [name, parent, head (m, T-pose, facing +Z, character's left = +X), tail, capsule radius].
static func bone_specs() -> Array:
	var specs: Array = [
		["Root", "", Vector3(0, 0, 0), Vector3(0, 0.1, 0), 0.0],
		["Hips", "Root", Vector3(0, 0.95, 0), Vector3(0, 1.05, 0), 0.12],
		["Spine", "Hips", Vector3(0, 1.05, 0), Vector3(0, 1.18, 0), 0.11],
		["Chest", "Spine", Vector3(0, 1.18, 0), Vector3(0, 1.32, 0), 0.12],
		["UpperChest", "Chest", Vector3(0, 1.32, 0), Vector3(0, 1.48, 0), 0.13],
		["Neck", "UpperChest", Vector3(0, 1.48, 0), Vector3(0, 1.57, 0), 0.045],
		["Head", "Neck", Vector3(0, 1.57, 0), Vector3(0, 1.79, 0), 0.1],
	]
	for side in [["Left", 1.0], ["Right", -1.0]]:
		var s: String = side[0]
		var x: float = side[1]
		specs.append_array([
			[s + "Shoulder", "UpperChest", Vector3(0.03 * x, 1.43, 0), Vector3(0.17 * x, 1.43, 0), 0.045],
			[s + "UpperArm", s + "Shoulder", Vector3(0.17 * x, 1.43, 0), Vector3(0.45 * x, 1.43, 0), 0.045],
			[s + "LowerArm", s + "UpperArm", Vector3(0.45 * x, 1.43, 0), Vector3(0.71 * x, 1.43, 0), 0.038],
			[s + "Hand", s + "LowerArm", Vector3(0.71 * x, 1.43, 0), Vector3(0.8 * x, 1.43, 0), 0.035],
			[s + "UpperLeg", "Hips", Vector3(0.1 * x, 0.92, 0), Vector3(0.1 * x, 0.5, 0), 0.065],
			[s + "LowerLeg", s + "UpperLeg", Vector3(0.1 * x, 0.5, 0), Vector3(0.1 * x, 0.09, 0), 0.05],
			[s + "Foot", s + "LowerLeg", Vector3(0.1 * x, 0.09, 0), Vector3(0.1 * x, 0.03, 0.13), 0.04],
			[s + "Toes", s + "Foot", Vector3(0.1 * x, 0.03, 0.13), Vector3(0.1 * x, 0.03, 0.2), 0.03],
			[s + "ThumbMetacarpal", s + "Hand", Vector3(0.73 * x, 1.42, 0.03), Vector3(0.76 * x, 1.415, 0.06), 0.012],
			[s + "ThumbProximal", s + "ThumbMetacarpal", Vector3(0.76 * x, 1.415, 0.06), Vector3(0.79 * x, 1.41, 0.08), 0.011],
			[s + "ThumbDistal", s + "ThumbProximal", Vector3(0.79 * x, 1.41, 0.08), Vector3(0.81 * x, 1.41, 0.09), 0.01],
		])
		var fingers := [["Index", 0.03, 1.0], ["Middle", 0.01, 1.08], ["Ring", -0.01, 1.0], ["Little", -0.03, 0.8]]
		for f: Array in fingers:
			var z: float = f[1]
			var k: float = f[2]
			var x0 := 0.8
			var x1 := x0 + 0.045 * k
			var x2 := x1 + 0.028 * k
			var x3 := x2 + 0.022 * k
			var prefix: String = s + f[0]
			specs.append_array([
				[prefix + "Proximal", s + "Hand", Vector3(x0 * x, 1.43, z), Vector3(x1 * x, 1.43, z), 0.01],
				[prefix + "Intermediate", prefix + "Proximal", Vector3(x1 * x, 1.43, z), Vector3(x2 * x, 1.43, z), 0.009],
				[prefix + "Distal", prefix + "Intermediate", Vector3(x2 * x, 1.43, z), Vector3(x3 * x, 1.43, z), 0.008],
			])
	return specs


## A right-handed basis whose +Y points along `dir`, with +Z kept as close to `forward` as possible.
static func basis_along(dir: Vector3, forward: Vector3 = Vector3.BACK) -> Basis:
	var y := dir.normalized()
	var ref := forward if absf(forward.dot(y)) < 0.95 else Vector3.UP
	var z := (ref - y * ref.dot(y)).normalized()
	var x := y.cross(z)
	return Basis(x, y, z)


## Global rest transforms of this rig (bone name -> Transform3D), and the T-pose in the same axes.
func compute_globals(pose: RestPose) -> Dictionary:
	var axes := Basis.IDENTITY
	if bone_axes == BoneAxes.X_ALONG_BONE_ROLLED:
		# Local +X along the bone (the rotation maps X onto Y), then 25° of roll about it.
		axes = Basis(Vector3.BACK, PI / 2.0) * Basis(Vector3.RIGHT, deg_to_rad(25.0))
	var globals := {}
	for spec: Array in bone_specs():
		var b := basis_along(spec[3] - spec[2]) if spec[0] != "Root" else Basis.IDENTITY
		globals[spec[0]] = Transform3D(b * axes, spec[2])
	if pose == RestPose.A_POSE:
		# Swing each arm down about its shoulder joint. Rotating about Z keeps basis_along's +Z
		# reference fixed, so every arm bone's A-pose frame is exactly its T-pose frame rotated.
		for side in [["Left", -1.0], ["Right", 1.0]]:
			var pivot: Vector3 = (globals[side[0] + "UpperArm"] as Transform3D).origin
			var swing := Transform3D(Basis(Vector3.BACK, side[1] * deg_to_rad(A_POSE_ARM_DEGREES)), Vector3.ZERO)
			var about_pivot := Transform3D(Basis.IDENTITY, pivot) * swing * Transform3D(Basis.IDENTITY, -pivot)
			for spec: Array in bone_specs():
				if _in_arm(spec[0], side[0]):
					globals[spec[0]] = about_pivot * (globals[spec[0]] as Transform3D)
	return globals


static func _in_arm(bone: String, side: String) -> bool:
	if not bone.begins_with(side):
		return false
	var rest := bone.substr(side.length())
	return rest in ["UpperArm", "LowerArm", "Hand"] or rest.begins_with("Thumb") or rest.begins_with("Index") \
			or rest.begins_with("Middle") or rest.begins_with("Ring") or rest.begins_with("Little")


func build() -> void:
	for child in get_children():
		if child.has_meta(GENERATED):
			remove_child(child)
			child.queue_free()
	skeleton = null
	modifier = null

	var rest_globals := compute_globals(rest_pose)
	t_pose_globals = compute_globals(RestPose.T_POSE)
	var specs := bone_specs()

	skeleton = Skeleton3D.new()
	skeleton.name = "Skeleton3D"
	skeleton.set_meta(GENERATED, true)
	for spec: Array in specs:
		var i := skeleton.add_bone(spec[0])
		if not String(spec[1]).is_empty():
			skeleton.set_bone_parent(i, skeleton.find_bone(spec[1]))
	for spec: Array in specs:
		var i := skeleton.find_bone(spec[0])
		var global: Transform3D = rest_globals[spec[0]]
		var parent_global := Transform3D.IDENTITY
		if not String(spec[1]).is_empty():
			parent_global = rest_globals[spec[1]]
		skeleton.set_bone_rest(i, parent_global.affine_inverse() * global)
	skeleton.reset_bone_poses()
	add_child(skeleton)

	_material = StandardMaterial3D.new()
	_material.albedo_color = color
	_material.roughness = 0.6
	for spec: Array in specs:
		var radius: float = spec[4]
		if radius <= 0.0:
			continue
		var head: Vector3 = spec[2]
		var tail: Vector3 = spec[3]
		# Shape in T-pose world space, then expressed in the bone's rest frame (A-pose included).
		var t_global: Transform3D = t_pose_globals[spec[0]]
		var length := head.distance_to(tail)
		var mesh_instance := MeshInstance3D.new()
		if spec[0] == "Head":
			var sphere := SphereMesh.new()
			sphere.radius = radius
			sphere.height = length
			mesh_instance.mesh = sphere
		else:
			var capsule := CapsuleMesh.new()
			capsule.radius = radius
			capsule.height = maxf(length + radius, 2.0 * radius + 0.001)
			mesh_instance.mesh = capsule
		mesh_instance.material_override = _material
		var shape_world := Transform3D(basis_along(tail - head), (head + tail) * 0.5)
		mesh_instance.transform = t_global.affine_inverse() * shape_world
		var attachment := BoneAttachment3D.new()
		attachment.name = "%s_attachment" % spec[0]
		attachment.bone_name = spec[0]
		skeleton.add_child(attachment)
		attachment.add_child(mesh_instance)

	if ClassDB.class_exists(&"AxisMocapModifier3D"):
		if mocap_skeleton == null:
			mocap_skeleton = MocapSkeleton.new()
			# The simulated performers walk 4 m circles side by side; in place they stay in frame.
			mocap_skeleton.lock_horizontal = true
		if (mocap_skeleton.bone_map as Dictionary).is_empty():
			mocap_skeleton.auto_map(skeleton, 0)
		if rest_pose != RestPose.T_POSE and not mocap_skeleton.is_calibrated():
			_calibrate_to_t_pose()
		modifier = ClassDB.instantiate(&"AxisMocapModifier3D")
		modifier.name = "AxisMocapModifier3D"
		skeleton.add_child(modifier)
		modifier.set(&"avatar_index", avatar_index)
		modifier.set(&"mocap_skeleton", mocap_skeleton)
		var receiver := get_node_or_null(receiver_path)
		if receiver != null:
			modifier.set(&"receiver", modifier.get_path_to(receiver))


## The T-pose (in this rig's own bone axes) local to each parent, indexed like the skeleton's bones.
func t_pose_locals() -> Array[Transform3D]:
	var out: Array[Transform3D] = []
	out.resize(skeleton.get_bone_count())
	for spec: Array in bone_specs():
		var parent_global := Transform3D.IDENTITY
		if not String(spec[1]).is_empty():
			parent_global = t_pose_globals[spec[1]]
		out[skeleton.find_bone(spec[0])] = parent_global.affine_inverse() * (t_pose_globals[spec[0]] as Transform3D)
	return out


## Poses the rig in its T-pose, e.g. for calibrating an A-pose rig.
func apply_t_pose() -> void:
	var locals := t_pose_locals()
	for i in locals.size():
		skeleton.set_bone_pose(i, locals[i])


## An A-pose rig's reference is its T-pose (in its own axes), not its rest. In a real project the
## performer stands in a T-pose, the rig is posed into one, and "Calibrate" stores both; here the
## performer side is the default Axis T-pose, so only the rig's side needs writing.
func _calibrate_to_t_pose() -> void:
	if mocap_skeleton.has_method(&"calibrate_reference_pose"):
		apply_t_pose()
		mocap_skeleton.call(&"calibrate_reference_pose", skeleton)
		skeleton.reset_bone_poses()
	else:
		var hips: Vector3 = AxisMocapReceiver.get_bone_rest_offsets(mocap_skeleton.source_skeleton)[0]
		mocap_skeleton.calibration = reference_pose_calibration(t_pose_locals(), hips)


## Calibration data for "performer in the default Axis T-pose with the Hips at `source_hips`, rig
## in `rig_locals`", in the layout of core/retarget/calibration.h (version 1): 59 source
## rotations, the source Hips position, then per target bone rotation, position and scale.
static func reference_pose_calibration(rig_locals: Array[Transform3D], source_hips: Vector3) -> PackedFloat32Array:
	const AXIS_BONES := 59
	var data := PackedFloat32Array([1.0, AXIS_BONES])
	for i in AXIS_BONES:
		data.append_array(PackedFloat32Array([0.0, 0.0, 0.0, 1.0]))
	data.append_array(PackedFloat32Array([source_hips.x, source_hips.y, source_hips.z, rig_locals.size()]))
	for t in rig_locals:
		var q := t.basis.get_rotation_quaternion()
		var s := t.basis.get_scale()
		data.append_array(PackedFloat32Array([q.x, q.y, q.z, q.w, t.origin.x, t.origin.y, t.origin.z, s.x, s.y, s.z]))
	return data
