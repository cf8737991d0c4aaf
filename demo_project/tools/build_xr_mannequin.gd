extends SceneTree
## Generates the demo's XR mannequin, res://xr_mannequin.tscn, once; the output is committed:
##   godot --headless --path demo_project -s res://tools/build_xr_mannequin.gd
## Its skeleton is tests/godot/project/rigs.gd's xr_body_rig(), the rig the XR tests measure: every
## SkeletonProfileHumanoid bone with the profile's reference rests, plus the XRBodyTracker joints the
## profile lacks (head tip, palms, wrists, metacarpals, finger tips). XRBodyModifier3D looks a bone
## up for each of its 76 joints and warns "Couldn't obtain bone for ..." for every one it misses,
## each time the scene enters the tree or the tracker changes. Switching the hands off in its
## body_update would silence it too, but also stop the hands and fingers, which the performer's
## suit tracks; with the bones the mannequin shows all of what AxisMocapReceiver publishes,
## including the last finger phalanges. Under an XRNode3D with an XRBodyModifier3D; one capsule per
## bone (a head sphere) that res://xr_mannequin.gd stretches from joint to joint each frame.

const MannequinScript := preload("res://xr_mannequin.gd")
## From the demo project's folder; rigs.gd needs nothing of its own project.
const RIGS_PATH := "../tests/godot/project/rigs.gd"
const TRACKER := &"/axis/chr00"
const COLOR := Color(0.95, 0.85, 0.3)


func _initialize() -> void:
	var rigs_file := ProjectSettings.globalize_path("res://").path_join(RIGS_PATH).simplify_path()
	var rigs: GDScript = load(rigs_file)
	if rigs == null:
		push_error("cannot load %s" % rigs_file)
		quit(1)
		return
	var root := Node3D.new()
	root.name = "XrMannequin"
	root.set_script(MannequinScript)
	var node := XRNode3D.new()
	node.name = "XRNode3D"
	node.tracker = TRACKER
	_add(root, root, node)
	var skeleton: Skeleton3D = rigs.xr_body_rig()
	_add(root, node, skeleton)
	var modifier := XRBodyModifier3D.new()
	modifier.name = "XRBodyModifier3D"
	modifier.body_tracker = TRACKER
	_add(root, skeleton, modifier)
	_add_segments(root, skeleton)

	var scene := PackedScene.new()
	var err := scene.pack(root)
	if err == OK:
		err = ResourceSaver.save(scene, "res://xr_mannequin.tscn")
	root.free()
	if err != OK:
		push_error("saving res://xr_mannequin.tscn failed (%s)" % error_string(err))
		quit(1)
		return
	print("built res://xr_mannequin.tscn")
	quit(0)


## `child` under `parent`, saved with `root`'s scene and reachable as %Name.
func _add(root: Node, parent: Node, child: Node) -> void:
	parent.add_child(child)
	child.owner = root
	child.unique_name_in_owner = child is XRNode3D or child is Skeleton3D or child is XRBodyModifier3D


## A capsule from each bone's parent joint to its joint (none for the root's children, the eyes, the
## jaw, and the joints that are points rather than bones: the head tip, inside the head's sphere, and
## the wrists and palms, inside the hands) and a sphere on the head, tagged with the bones
## xr_mannequin.gd places them by.
func _add_segments(root: Node, skeleton: Skeleton3D) -> void:
	var material := StandardMaterial3D.new()
	material.albedo_color = COLOR
	material.roughness = 0.6
	var capsules := {}  # radius -> one unit-height CapsuleMesh shared by its bones
	var skipped_parent := skeleton.find_bone("Root")
	for b in skeleton.get_bone_count():
		var p := skeleton.get_bone_parent(b)
		var bone_name := skeleton.get_bone_name(b)
		if p < 0 or p == skipped_parent or bone_name.ends_with("Eye") or bone_name in ["Jaw", "HeadTip"] \
				or bone_name.ends_with("Wrist") or bone_name.ends_with("Palm"):
			continue
		var radius := _radius(skeleton.get_bone_name(p))
		if not capsules.has(radius):
			var mesh := CapsuleMesh.new()
			mesh.radius = radius
			mesh.height = maxf(1.0, 2.0 * radius + 0.001)  # stretched along +Y to the bone's length
			capsules[radius] = mesh
		_add_segment(root, skeleton, bone_name, skeleton.get_bone_name(p), capsules[radius], material)
	var sphere := SphereMesh.new()
	sphere.radius = 0.1
	sphere.height = 0.22
	_add_segment(root, skeleton, "Head", "", sphere, material)


func _add_segment(root: Node, skeleton: Skeleton3D, bone: String, parent: String, mesh: Mesh, material: Material) -> void:
	var instance := MeshInstance3D.new()
	instance.name = bone + "Segment"
	instance.mesh = mesh
	instance.material_override = material
	instance.set_meta(MannequinScript.SEGMENT_BONE, bone)
	instance.set_meta(MannequinScript.SEGMENT_PARENT, parent)
	_add(root, skeleton, instance)


static func _radius(bone_name: String) -> float:
	for finger in ["Thumb", "Index", "Middle", "Ring", "Little"]:
		if bone_name.contains(finger):
			return 0.009
	if bone_name.ends_with("Hand"):
		return 0.012
	if bone_name in ["Hips", "Spine", "Chest", "UpperChest"]:
		return 0.1
	return 0.045
