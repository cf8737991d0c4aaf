@tool
extends EditorScenePostImportPlugin
## Keeps the BoneMap set in the import dock (Advanced Import Settings > the skeleton > Retarget >
## Bone Map) on the imported Skeleton3D, where MocapSkeleton.auto_map reads it before any guess:
## {"origin": "BoneMap (import dock)", "bones": {SkeletonProfileHumanoid name: bone name}}. Godot's
## own retarget renames the bones to the profile's names, after this runs for the file's bones:
## auto_map finds a table's bone by its name or, renamed, by its role. Registered by
## axis_mocap_plugin.gd.

const META := &"axis_mocap_humanoid"


func _internal_process(category: int, _base_node: Node, node: Node, _resource: Resource) -> void:
	if category != INTERNAL_IMPORT_CATEGORY_NODE or not (node is Skeleton3D):
		return
	var bone_map = get_option_value(&"retarget/bone_map")
	if not (bone_map is BoneMap) or (bone_map as BoneMap).profile == null:
		return
	var map := bone_map as BoneMap
	var skeleton := node as Skeleton3D
	var bones := {}
	for i in map.profile.bone_size:
		var profile_name := String(map.profile.get_bone_name(i))
		var original := String(map.get_skeleton_bone_name(profile_name))
		if skeleton.find_bone(profile_name) >= 0 and (original.is_empty() or skeleton.find_bone(original) < 0):
			bones[profile_name] = profile_name  # renamed to the profile already
		elif not original.is_empty() and skeleton.find_bone(original) >= 0:
			bones[profile_name] = original
	if not bones.is_empty():
		skeleton.set_meta(META, {"origin": "BoneMap (import dock)", "bones": bones})
