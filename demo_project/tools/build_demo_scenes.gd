extends SceneTree
## Generates the demo's saved mannequins and their bone mappings, once; the output is committed:
##   godot --headless --path demo_project -s res://tools/build_demo_scenes.gd
## writes res://mannequin/mannequin_t_pose.tscn, mannequin_a_pose.tscn (rest pose, capsules) and
## res://mannequin/t_pose_mapping.tres, a_pose_mapping.tres (auto-mapped MocapSkeleton resources;
## the A-pose one calibrated so that the performer's T-pose is the rig's T-pose).

const Builder := preload("res://mannequin/mannequin_builder.gd")
const MannequinScript := preload("res://mannequin/mannequin.gd")


func _initialize() -> void:
	var ok := _build("mannequin_t_pose", Builder.RestPose.T_POSE, Builder.BoneAxes.Y_ALONG_BONE)
	ok = _build("mannequin_a_pose", Builder.RestPose.A_POSE, Builder.BoneAxes.X_ALONG_BONE_ROLLED) and ok
	quit(0 if ok else 1)


func _build(name: String, pose: Builder.RestPose, axes: Builder.BoneAxes) -> bool:
	var root := Builder.build(name.to_pascal_case(), pose, axes, MannequinScript)
	get_root().add_child(root)
	var skeleton: Skeleton3D = root.get_node(^"Skeleton3D")

	var mapping := MocapSkeleton.new()
	# The simulated performers walk 4 m circles side by side; in place they stay in frame.
	mapping.lock_horizontal = true
	mapping.auto_map(skeleton)
	var problems := mapping.validate(skeleton)
	if not problems.is_empty():
		push_error("%s: auto-map left problems: %s" % [name, problems])
		return false
	if pose != Builder.RestPose.T_POSE:
		# In a real project the performer stands in a T-pose, the rig is posed into one and
		# Calibrate stores both; here the performer side is the default Axis T-pose.
		var t_pose := Builder.locals_of(skeleton, Builder.compute_globals(Builder.RestPose.T_POSE, axes))
		for i in t_pose.size():
			skeleton.set_bone_pose(i, t_pose[i])
		if not mapping.calibrate_reference_pose(skeleton):
			push_error("%s: calibrate_reference_pose failed" % name)
			return false
		skeleton.reset_bone_poses()
	var mapping_path := "res://mannequin/%s_mapping.tres" % name.trim_prefix("mannequin_")
	var scene := PackedScene.new()
	var err := scene.pack(root)
	if err == OK:
		err = ResourceSaver.save(scene, "res://mannequin/%s.tscn" % name)
	if err == OK:
		err = ResourceSaver.save(mapping, mapping_path)
	root.queue_free()
	if err != OK:
		push_error("%s: saving failed (%s)" % [name, error_string(err)])
		return false
	print("built res://mannequin/%s.tscn and %s" % [name, mapping_path])
	return true
