@tool
extends GLTFDocumentExtension
## Keeps the VRM humanoid table of an imported glTF / VRM file on its Skeleton3D, where
## MocapSkeleton.auto_map reads it before any guess: VRM 0.x `extensions.VRM.humanoid.humanBones`
## (a list of {bone, node}) and VRM 1.0 `extensions.VRMC_vrm.humanoid.humanBones` ({role: {node}}).
## The metadata is MocapSkeleton's kHumanoidMeta: {"origin": String, "bones": {role: bone name}};
## the roles stay VRM's (hips, leftUpperArm, leftThumbProximal ...), which auto_map reads as names.
## Registered by axis_mocap_plugin.gd, so it works without any VRM addon.

const META := &"axis_mocap_humanoid"


## Only files that use a VRM extension involve this one.
func _import_preflight(_state: GLTFState, extensions: PackedStringArray) -> Error:
	return OK if extensions.has("VRM") or extensions.has("VRMC_vrm") else ERR_SKIP


func _import_post(state: GLTFState, _root: Node) -> Error:
	var extensions: Dictionary = state.json.get("extensions", {})
	var origin := ""
	var roles := {}  # VRM role -> glTF node index
	if extensions.get("VRMC_vrm") is Dictionary:
		origin = "VRM 1.0 humanBones"
		var humanoid: Dictionary = extensions["VRMC_vrm"].get("humanoid", {})
		var bones: Dictionary = humanoid.get("humanBones", {})
		for role: String in bones:
			if bones[role] is Dictionary:
				roles[role] = int(bones[role].get("node", -1))
	elif extensions.get("VRM") is Dictionary:
		origin = "VRM 0.x humanBones"
		var humanoid: Dictionary = extensions["VRM"].get("humanoid", {})
		for entry in humanoid.get("humanBones", []):
			if entry is Dictionary and entry.has("bone"):
				roles[String(entry["bone"])] = int(entry.get("node", -1))
	if roles.is_empty():
		return OK
	var nodes := state.get_nodes()
	var skeletons := state.get_skeletons()
	var tables := {}  # glTF skeleton index -> {role: bone name}
	for role: String in roles:
		var index: int = roles[role]
		if index < 0 or index >= nodes.size():
			push_warning("Axis Mocap: %s role %s names no node (%d)" % [origin, role, index])
			continue
		var node: GLTFNode = nodes[index]
		if node.skeleton < 0:
			continue
		# The importer names the bone after its (uniquified) glTF node.
		if not tables.has(node.skeleton):
			tables[node.skeleton] = {}
		tables[node.skeleton][role] = String(node.resource_name)
	for skeleton_index: int in tables:
		if skeleton_index >= skeletons.size():
			continue
		var skeleton: Skeleton3D = (skeletons[skeleton_index] as GLTFSkeleton).get_godot_skeleton()
		if skeleton != null:
			skeleton.set_meta(META, {"origin": origin, "bones": tables[skeleton_index]})
	return OK
