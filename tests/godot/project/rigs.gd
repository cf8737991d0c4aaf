# Test rigs built in code (no imported assets needed).
extends RefCounted

const STUDIO := AxisMocapReceiver.SKELETON_AXIS_STUDIO


## The Axis skeleton itself (Axis Studio by default, or `kind`'s: Axis Neuron has Spine3 where
## Axis Studio has Neck1): Axis bone names, identity rest rotations, the standard offsets.
static func axis_rig(kind: int = STUDIO) -> Skeleton3D:
	var skeleton := Skeleton3D.new()
	skeleton.name = "Skeleton3D"
	var names := AxisMocapReceiver.get_bone_names(kind)
	var parents := AxisMocapReceiver.get_bone_parents(kind)
	var offsets := AxisMocapReceiver.get_bone_rest_offsets(kind)
	for i in names.size():
		skeleton.add_bone(names[i])
	for i in names.size():
		skeleton.set_bone_parent(i, parents[i])
		skeleton.set_bone_rest(i, Transform3D(Basis(), offsets[i]))
	skeleton.reset_bone_poses()
	return skeleton


# name, parent, offset (metres): a SkeletonProfileHumanoid-named body without fingers.
const HUMANOID := [
	["Root", "", Vector3(0, 0, 0)],
	["Hips", "Root", Vector3(0, 0.95, 0)],
	["Spine", "Hips", Vector3(0, 0.1, 0)],
	["Chest", "Spine", Vector3(0, 0.12, 0)],
	["UpperChest", "Chest", Vector3(0, 0.12, 0)],
	["Neck", "UpperChest", Vector3(0, 0.15, 0)],
	["Head", "Neck", Vector3(0, 0.1, 0)],
	["LeftShoulder", "UpperChest", Vector3(0.05, 0.1, 0)],
	["LeftUpperArm", "LeftShoulder", Vector3(0.12, 0, 0)],
	["LeftLowerArm", "LeftUpperArm", Vector3(0.27, 0, 0)],
	["LeftHand", "LeftLowerArm", Vector3(0.25, 0, 0)],
	["RightShoulder", "UpperChest", Vector3(-0.05, 0.1, 0)],
	["RightUpperArm", "RightShoulder", Vector3(-0.12, 0, 0)],
	["RightLowerArm", "RightUpperArm", Vector3(-0.27, 0, 0)],
	["RightHand", "RightLowerArm", Vector3(-0.25, 0, 0)],
	["LeftUpperLeg", "Hips", Vector3(0.09, -0.05, 0)],
	["LeftLowerLeg", "LeftUpperLeg", Vector3(0, -0.42, 0)],
	["LeftFoot", "LeftLowerLeg", Vector3(0, -0.42, 0)],
	["LeftToes", "LeftFoot", Vector3(0, -0.05, 0.12)],
	["RightUpperLeg", "Hips", Vector3(-0.09, -0.05, 0)],
	["RightLowerLeg", "RightUpperLeg", Vector3(0, -0.42, 0)],
	["RightFoot", "RightLowerLeg", Vector3(0, -0.42, 0)],
	["RightToes", "RightFoot", Vector3(0, -0.05, 0.12)],
]


## A humanoid with Godot's profile names whose rests are rotated arbitrarily (every bone a
## different axis and angle, like a rig exported from another tool), joint positions kept: each
## offset is expressed in the parent's rotated frame, so the rig still stands upright facing +Z.
## Every SkeletonProfileHumanoid bone, with the profile's reference pose as the rest: the rig
## Godot's own retarget, XRBodyModifier3D and XRHandModifier3D are made for.
static func profile_rig(rig_name: String = "Skeleton3D") -> Skeleton3D:
	var profile := SkeletonProfileHumanoid.new()
	var skeleton := Skeleton3D.new()
	skeleton.name = rig_name
	for i in profile.bone_size:
		skeleton.add_bone(profile.get_bone_name(i))
	for i in profile.bone_size:
		var parent := profile.get_bone_parent(i)
		if parent != &"":
			skeleton.set_bone_parent(i, skeleton.find_bone(parent))
		skeleton.set_bone_rest(i, profile.get_reference_pose(i))
	skeleton.reset_bone_poses()
	return skeleton


## Fingers as XRBodyTracker names them ("Little" is OpenXR's pinky).
const XR_FINGERS := ["Thumb", "Index", "Middle", "Ring", "Little"]
## Where a finger's metacarpal joint sits on the way from the wrist to its knuckle: Axis Studio's
## template puts its InHand joints (the joints the XR publisher drives the metacarpals from) about
## 40% of the way from the hand to the finger's first joint.
const METACARPAL_FRACTION := 0.4


## profile_rig() plus the joints of XRBodyTracker that SkeletonProfileHumanoid has no bone for:
## HeadTip, each hand's Palm and Wrist, the index-to-little metacarpals (between the hand and the
## proximal, which the profile hangs from the hand) and the five finger tips. XRBodyModifier3D looks
## a bone up for every joint and warns once per missing one; with these it finds them all and shows
## the last phalanges and the back of the hand, which AxisMocapReceiver publishes. The extra bones
## come after the profile's, so bone i is the same bone as in profile_rig(). Their rests follow the
## XR publisher's conventions (src/core/xr/xr_body_map.cpp): each turns with the joint it is drawn
## from (XrBodyMap::reference_joint), a tip lies one distal phalanx beyond the distal, the head tip
## one neck-to-head length above the head, the palm half way from the middle metacarpal to the
## middle proximal, the wrist on the hand.
static func xr_body_rig(rig_name: String = "Skeleton3D") -> Skeleton3D:
	var skeleton := profile_rig(rig_name)
	_add_tip(skeleton, "Head", "HeadTip")
	for side in ["Left", "Right"]:
		var hand := skeleton.find_bone(side + "Hand")
		_add_xr_bone(skeleton, side + "Wrist", hand, Transform3D())
		for finger in XR_FINGERS:
			_add_tip(skeleton, side + finger + "Distal", side + finger + "Tip")
			if finger != "Thumb": # the profile has the thumb's metacarpal
				var proximal := skeleton.find_bone(side + finger + "Proximal")
				_insert_metacarpal(skeleton, hand, proximal, side + finger + "Metacarpal")
		# Both in the hand's frame: the middle metacarpal hangs from the hand, its proximal from it.
		var metacarpal := skeleton.get_bone_rest(skeleton.find_bone(side + "MiddleMetacarpal"))
		var knuckle := metacarpal * skeleton.get_bone_rest(skeleton.find_bone(side + "MiddleProximal")).origin
		_add_xr_bone(skeleton, side + "Palm", hand, Transform3D(Basis(), (metacarpal.origin + knuckle) * 0.5))
	skeleton.reset_bone_poses()
	return skeleton


## `bone_name` under `parent` with the local rest `rest`.
static func _add_xr_bone(skeleton: Skeleton3D, bone_name: String, parent: int, rest: Transform3D) -> int:
	skeleton.add_bone(bone_name)
	var b := skeleton.get_bone_count() - 1
	skeleton.set_bone_parent(b, parent)
	skeleton.set_bone_rest(b, rest)
	return b


## A tip under `from`, as far beyond it as `from` lies beyond its parent, along `from`.
static func _add_tip(skeleton: Skeleton3D, from_name: String, tip_name: String) -> void:
	var from := skeleton.find_bone(from_name)
	var rest := skeleton.get_bone_rest(from)
	_add_xr_bone(skeleton, tip_name, from, Transform3D(Basis(), rest.basis.inverse() * rest.origin))


## A metacarpal between `hand` and `proximal` (a child of the hand): turned like the proximal, at
## METACARPAL_FRACTION of the way to it; the proximal's rest is rewritten so it stays where it was.
static func _insert_metacarpal(skeleton: Skeleton3D, hand: int, proximal: int, metacarpal_name: String) -> void:
	var rest := skeleton.get_bone_rest(proximal)
	var metacarpal := _add_xr_bone(skeleton, metacarpal_name, hand, Transform3D(rest.basis, rest.origin * METACARPAL_FRACTION))
	skeleton.set_bone_parent(proximal, metacarpal)
	skeleton.set_bone_rest(proximal, Transform3D(Basis(), rest.basis.inverse() * (rest.origin * (1.0 - METACARPAL_FRACTION))))


static func rotated_humanoid_rig() -> Skeleton3D:
	var skeleton := Skeleton3D.new()
	skeleton.name = "Skeleton3D"
	for entry in HUMANOID:
		skeleton.add_bone(entry[0])
	var global_rotation := []
	for i in HUMANOID.size():
		var entry: Array = HUMANOID[i]
		var parent_rotation := Quaternion()
		if entry[1] != "":
			var parent := skeleton.find_bone(entry[1])
			skeleton.set_bone_parent(i, parent)
			parent_rotation = global_rotation[parent]
		var axis := Vector3(sin(i * 1.7 + 0.3), cos(i * 0.9), sin(i * 2.3 + 1.0)).normalized()
		var angle := 0.4 + 0.35 * float(i % 5)
		var local := Quaternion(axis, angle)
		global_rotation.append(parent_rotation * local)
		skeleton.set_bone_rest(i, Transform3D(Basis(local), parent_rotation.inverse() * (entry[2] as Vector3)))
	skeleton.reset_bone_poses()
	return skeleton


## Global rest rotation of a bone (the product of the local rests up the chain).
static func global_rest_rotation(skeleton: Skeleton3D, bone: int) -> Quaternion:
	return skeleton.get_bone_global_rest(bone).basis.get_rotation_quaternion()
