@tool
extends RefCounted
## What the mapping table shows, computed without any UI so tests can check it: the Axis bones in
## groups (body, then each hand), the target skeleton's bone names, which target bones are used
## twice, and the validation messages from MocapSkeleton.validate().

const NONE_LABEL := "(none)"


## [[group title, PackedStringArray of Axis bone names], ...]: body, left hand, right hand, for a
## stream of skeleton `kind` (AxisMocapReceiver.SkeletonKind).
static func axis_bone_groups(kind: int = AxisMocapReceiver.SKELETON_AXIS_STUDIO) -> Array:
	return [
		["Body", MocapSkeleton.get_body_bone_names(kind)],
		["Left hand", MocapSkeleton.get_hand_bone_names(true, kind)],
		["Right hand", MocapSkeleton.get_hand_bone_names(false, kind)],
	]


## The skeleton kind that drives `mocap` in `root`'s scene: the skeleton_kind of the receiver of a
## modifier using it (the one source of truth), else the kind the map was made for.
static func stream_kind(mocap: MocapSkeleton, root: Node) -> int:
	var modifier := find_modifier_for(mocap, root)
	if modifier != null:
		var path: NodePath = modifier.receiver
		var receiver := modifier.get_node_or_null(path) if not path.is_empty() else null
		if receiver is AxisMocapReceiver:
			return (receiver as AxisMocapReceiver).skeleton_kind
	return mocap.source_skeleton if mocap != null else AxisMocapReceiver.SKELETON_AXIS_STUDIO


static func target_bone_names(skeleton: Skeleton3D) -> PackedStringArray:
	var names := PackedStringArray()
	if skeleton == null:
		return names
	for i in skeleton.get_bone_count():
		names.append(skeleton.get_bone_name(i))
	return names


## Target bone name -> Array of Axis bones mapped onto it, for the target bones used more than once.
static func duplicate_targets(mocap: MocapSkeleton) -> Dictionary:
	var users := {}
	var map: Dictionary = mocap.bone_map
	for axis_bone: Variant in map:
		var target := String(map[axis_bone])
		if target.is_empty():
			continue
		if not users.has(target):
			users[target] = []
		(users[target] as Array).append(String(axis_bone))
	var dups := {}
	for target: String in users:
		if (users[target] as Array).size() > 1:
			dups[target] = users[target]
	return dups


## Mapped target names that the skeleton does not have (e.g. a mapping made for another rig).
static func missing_targets(mocap: MocapSkeleton, skeleton: Skeleton3D) -> PackedStringArray:
	var out := PackedStringArray()
	if skeleton == null:
		return out
	var map: Dictionary = mocap.bone_map
	for axis_bone: Variant in map:
		var target := String(map[axis_bone])
		if not target.is_empty() and skeleton.find_bone(target) < 0:
			out.append(target)
	return out


## The problems to show under the table for a stream of skeleton `kind` (-1: the kind the map was
## made for); empty means the mapping is usable.
static func problems(mocap: MocapSkeleton, skeleton: Skeleton3D, kind: int = -1) -> PackedStringArray:
	if skeleton == null:
		return PackedStringArray(
			["No target Skeleton3D: add the AxisMocapModifier3D as a child of one, or pick one above."]
		)
	return mocap.validate(skeleton, kind)


## Counts for the header line: {mapped, total}.
static func summary(mocap: MocapSkeleton) -> Dictionary:
	var map: Dictionary = mocap.bone_map
	var mapped := 0
	for axis_bone: Variant in map:
		if not String(map[axis_bone]).is_empty():
			mapped += 1
	return {"mapped": mapped, "total": MocapSkeleton.get_axis_bone_names().size()}


## The Skeleton3D that a MocapSkeleton is meant for, searched in `root`'s scene: the skeleton of an
## AxisMocapModifier3D using it, else the first Skeleton3D.
static func find_skeleton_for(mocap: MocapSkeleton, root: Node) -> Skeleton3D:
	if root == null:
		return null
	var modifier := find_modifier_for(mocap, root)
	if modifier != null:
		return modifier.get_skeleton()
	if root is Skeleton3D:
		return root
	var found := root.find_children("*", "Skeleton3D", true, false)
	if found.is_empty():
		return null
	return found[0] as Skeleton3D


static func find_modifier_for(mocap: MocapSkeleton, root: Node) -> AxisMocapModifier3D:
	if root == null:
		return null
	for node: Node in root.find_children("*", "AxisMocapModifier3D", true, false):
		var modifier := node as AxisMocapModifier3D
		if modifier.mocap_skeleton == mocap:
			return modifier
	return null


## All nodes of `wanted_class` under and including `root`.
static func nodes_of_class(root: Node, wanted_class: String) -> Array[Node]:
	var out: Array[Node] = []
	if root == null:
		return out
	if root.is_class(wanted_class):
		out.append(root)
	out.append_array(root.find_children("*", wanted_class, true, false))
	return out


## The auto-map report in words (MocapSkeleton.auto_map's result): how many bones were mapped and
## how (the file's humanoid table, names, structure), then each decision the names alone would not
## have made, each Axis bone left out and why, and the rig's bones taken for tips.
static func describe_auto_map(report: Dictionary) -> String:
	var lines := PackedStringArray()
	var how := PackedStringArray()
	var table: String = report.get("table", "")
	if int(report.get("from_table", 0)) > 0:
		how.append("%d from the %s" % [int(report["from_table"]), table])
	if int(report.get("by_name", 0)) > 0:
		how.append("%d by name" % int(report["by_name"]))
	if int(report.get("by_structure", 0)) > 0:
		how.append("%d by structure" % int(report["by_structure"]))
	var summary := "Auto-map: %d bones mapped" % int(report.get("mapped", 0))
	if not how.is_empty():
		summary += " (" + ", ".join(how) + ")"
	lines.append(summary + ".")
	if not table.is_empty():
		lines.append("Used the %s the file carries before any guess." % table)
	for decision: Dictionary in report.get("decisions", []):
		if decision["how"] == "structure":
			lines.append("By structure: %s -> %s (%s)" % [decision["axis"], decision["target"], decision["why"]])
	for decision: Dictionary in report.get("decisions", []):
		if decision["how"] == "left out":
			lines.append("Left out: %s (%s)" % [decision["axis"], decision["why"]])
	for note: Dictionary in report.get("target_notes", []):
		lines.append("Not mapped: %s (%s)" % [note["target"], note["why"]])
	return "\n".join(lines)
