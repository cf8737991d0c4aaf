@tool
extends Node3D
## A saved capsule mannequin (mannequin_t_pose.tscn, mannequin_a_pose.tscn; generated once by
## res://tools/build_demo_scenes.gd). Where it is used, an AxisMocapModifier3D under its Skeleton3D
## drives it, with the bone mapping saved as a MocapSkeleton .tres (see main.tscn).

@export var color := Color(0.85, 0.55, 0.3):
	set(value):
		color = value
		if material != null:
			material.albedo_color = value
## The capsules' material, local to each instance.
@export var material: StandardMaterial3D:
	set(value):
		material = value
		if material != null:
			material.albedo_color = color

var skeleton: Skeleton3D:
	get:
		return get_node_or_null(^"Skeleton3D") as Skeleton3D
## The modifier added under the skeleton where the mannequin is instanced (null if none).
var modifier: AxisMocapModifier3D:
	get:
		var sk := skeleton
		if sk == null:
			return null
		for child in sk.get_children():
			if child is AxisMocapModifier3D:
				return child
		return null
var mocap_skeleton: MocapSkeleton:
	get:
		return modifier.mocap_skeleton if modifier != null else null
var avatar_index: int:
	get:
		return modifier.avatar_index if modifier != null else 0
	set(value):
		if modifier != null:
			modifier.avatar_index = value
