extends RefCounted
## Builds the capsule mannequin (a Skeleton3D with SkeletonProfileHumanoid names, capsules on
## BoneAttachment3D nodes) so the demo ships no third-party art. Used once, by
## res://tools/build_demo_scenes.gd, whose output (mannequin_*.tscn, *_mapping.tres) is committed:
## the scenes are saved, so their nodes show in the Scene dock like any imported character.
##
## The rest pose is a T-pose or an A-pose, and the bone axes either follow Godot's humanoid
## convention (+Y from joint to child) or point +X along the bone with a roll, like many DCC
## exports. Retargeting measures world-space deltas, so both rigs follow the same performer.

enum RestPose { T_POSE, A_POSE }
enum BoneAxes { Y_ALONG_BONE, X_ALONG_BONE_ROLLED }

const A_POSE_ARM_DEGREES := 45.0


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


## Global rest transforms (bone name -> Transform3D) of a rig with these bone axes in this pose.
static func compute_globals(pose: RestPose, bone_axes: BoneAxes) -> Dictionary:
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


## Parent-relative transforms of `globals`, indexed like the skeleton's bones.
static func locals_of(skeleton: Skeleton3D, globals: Dictionary) -> Array[Transform3D]:
	var out: Array[Transform3D] = []
	out.resize(skeleton.get_bone_count())
	for spec: Array in bone_specs():
		var parent_global := Transform3D.IDENTITY
		if not String(spec[1]).is_empty():
			parent_global = globals[spec[1]]
		out[skeleton.find_bone(spec[0])] = parent_global.affine_inverse() * (globals[spec[0]] as Transform3D)
	return out


## The mannequin as a scene root named `name`: Skeleton3D with rests (and poses) in `pose`, a
## capsule per bone on a BoneAttachment3D, everything owned by the root so it can be packed.
static func build(name: String, pose: RestPose, bone_axes: BoneAxes, root_script: Script) -> Node3D:
	var root := Node3D.new()
	root.name = name
	root.set_script(root_script)
	var rest_globals := compute_globals(pose, bone_axes)
	var t_pose_globals := compute_globals(RestPose.T_POSE, bone_axes)
	var specs := bone_specs()

	var skeleton := Skeleton3D.new()
	skeleton.name = "Skeleton3D"
	for spec: Array in specs:
		var i := skeleton.add_bone(spec[0])
		if not String(spec[1]).is_empty():
			skeleton.set_bone_parent(i, skeleton.find_bone(spec[1]))
	var rests := locals_of(skeleton, rest_globals)
	for i in rests.size():
		skeleton.set_bone_rest(i, rests[i])
	skeleton.reset_bone_poses()
	root.add_child(skeleton)
	skeleton.owner = root

	# One material per instance (local to scene), tinted by the root's `color`.
	var material := StandardMaterial3D.new()
	material.resource_local_to_scene = true
	material.roughness = 0.6
	root.set(&"material", material)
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
		mesh_instance.name = "Mesh"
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
		mesh_instance.material_override = material
		var shape_world := Transform3D(basis_along(tail - head), (head + tail) * 0.5)
		mesh_instance.transform = t_global.affine_inverse() * shape_world
		var attachment := BoneAttachment3D.new()
		attachment.name = "%s_attachment" % spec[0]
		attachment.bone_name = spec[0]
		# Saved where the rest pose puts it, so the rig stands even before its first update.
		attachment.transform = rest_globals[spec[0]]
		skeleton.add_child(attachment)
		attachment.owner = root
		attachment.add_child(mesh_instance)
		mesh_instance.owner = root
	return root
