# Generation C props end to end: the in-process simulator sends a stick in the right hand, the
# receiver decodes it, and an AxisMocapProp3D follows it next to the hand.
extends "res://test_case.gd"


## A receiver named Receiver under this test: the simulator at 60 Hz with its stick (rigid body 1).
func add_receiver() -> AxisMocapReceiver:
	var receiver := AxisMocapReceiver.new()
	receiver.name = "Receiver"
	receiver.simulate = true
	receiver.simulator_prop = true
	receiver.simulator_rate = 60
	add_child(receiver)
	return receiver


func test_prop_node_follows_the_simulated_stick_in_the_right_hand() -> void:
	var receiver := add_receiver()
	var prop := AxisMocapProp3D.new()
	prop.receiver = NodePath("../Receiver")
	prop.rigid_body_id = 1
	add_child(prop)
	check(await wait_until(func(): return prop.is_tracking()), "the prop is tracked")
	var bodies := receiver.get_rigid_bodies(0)
	check_eq(bodies.size(), 1, "one rigid body")
	if bodies.size() == 1:
		var b: Dictionary = bodies[0]
		check_eq(b["id"], 1, "id 1")
		check_eq(b["bone_name"], "RightHand", "attached to the right hand")
		check(b["rotation"].is_normalized(), "rotation normalised")
	# The stick sits a few centimetres from the right hand, in the skeleton's space, as both move.
	var hand := AxisMocapReceiver.get_bone_names(AxisMocapReceiver.SKELETON_AXIS_STUDIO).find("RightHand")
	var start := prop.transform.origin
	var moved: bool = await wait_until(func(): return prop.transform.origin.distance_to(start) > 0.05, 10.0)
	check(moved, "the prop moves")
	receiver.stop() # freeze the newest frame so prop and hand are read from the same one
	await wait_frames(2)
	var hand_t := receiver.get_bone_global_transform(0, hand)
	var offset := hand_t.origin.distance_to(prop.transform.origin)
	check(offset > 0.05 and offset < 0.15, "prop %.3f m from the right hand" % offset)
	check_rotation(prop.transform.basis.get_rotation_quaternion(), hand_t.basis.get_rotation_quaternion(), 0.5,
			"the prop turns with the hand")
	var grounded := receiver.get_grounded_bones(0)
	var feet := [3, 6] # RightFoot, LeftFoot
	for bone in grounded:
		check(bone in feet, "only feet are grounded, got %d" % bone)
	check(prop.is_tracking(), "still tracking the last frame after stop")


func test_prop_with_an_unknown_id_is_not_tracked() -> void:
	var receiver := add_receiver()
	var prop := AxisMocapProp3D.new()
	prop.receiver = NodePath("../Receiver")
	prop.rigid_body_id = 99
	add_child(prop)
	check(await wait_until(func(): return receiver.get_rigid_bodies(0).size() > 0), "frames with a prop arrive")
	await wait_frames(3)
	check(not prop.is_tracking(), "id 99 is not tracked")
	check_eq(prop.transform, Transform3D(), "the transform is left alone")
	receiver.simulator_prop = false
	check(await wait_until(func(): return receiver.get_rigid_bodies(0).is_empty()), "gen B frames carry no props")


# The receiver hands each prop its body: a prop added before its receiver, a receiver restarted,
# a prop freed first and a receiver freed first all keep the others following.
func test_props_follow_across_restart_and_either_freed_first() -> void:
	var early := AxisMocapProp3D.new()
	early.receiver = NodePath("../Receiver") # nothing there yet
	early.rigid_body_id = 1
	add_child(early)
	await wait_frames(2)
	check(not early.is_tracking(), "no receiver yet: not tracked")
	var receiver := add_receiver()
	var doomed := AxisMocapProp3D.new()
	doomed.receiver = NodePath("../Receiver")
	add_child(doomed)
	check(await wait_until(func(): return early.is_tracking() and doomed.is_tracking()),
			"a prop added before its receiver and one added after both follow it")
	doomed.free() # freed first: the receiver goes on with the others
	receiver.stop()
	receiver.start()
	check(await wait_until(func(): return receiver.get_rigid_bodies(0).size() > 0), "the restarted session sends props")
	var before := early.transform
	check(await wait_until(func(): return early.transform != before), "the prop follows the restarted receiver")
	receiver.free() # the receiver freed first
	await wait_frames(2)
	check(not early.is_tracking(), "no receiver: not tracked")
	add_receiver()
	check(await wait_until(func(): return early.is_tracking()), "a new receiver at the path is found")
	early.receiver = NodePath()
	await wait_frames(2)
	check(not early.is_tracking(), "no receiver path: not tracked")
