# AxisMocapModifier3D.retarget_on_receive_thread: the receiver's thread retargets every stream frame
# and the main thread only sets the bones. The rig shows the same pose as when the main thread
# retargets; a rig whose root an animation moves, an interpolation delay, or the switch turned off
# keep the work on the main thread; an inactive or freed modifier stops the receive thread's work.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")


func make_receiver() -> AxisMocapReceiver:
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	receiver.simulator_rate = 120
	add_child(receiver)
	return receiver


func retargets(receiver: AxisMocapReceiver) -> int:
	return receiver.get_stats()["receive_thread_retargets"]


## Retargets the receive thread does over the next `frames` render frames.
func retargets_over(receiver: AxisMocapReceiver, frames: int) -> int:
	var before := retargets(receiver)
	await wait_frames(frames)
	return retargets(receiver) - before


func stream_frames(receiver: AxisMocapReceiver) -> int:
	return receiver.get_avatars()[0]["frames"]


## Two copies of a rig (axis_rig or profile_rig) on one avatar, the first retargeted on the receive
## thread, the second on the main thread.
func rig_pair(receiver: AxisMocapReceiver, profile: bool, mocap_setup: Callable = func(_m): pass) -> Array:
	var pair := []
	for threaded in [true, false]:
		var skeleton := Rigs.profile_rig() if profile else Rigs.axis_rig()
		add_child(skeleton)
		var mocap := MocapSkeleton.new()
		mocap.hips_mode = MocapSkeleton.HIPS_ON
		mocap.auto_map(skeleton)
		mocap_setup.call(mocap)
		var modifier := add_modifier(skeleton, receiver, mocap)
		modifier.retarget_on_receive_thread = threaded
		pair.append(modifier)
	check(await wait_until(func(): return pair.all(func(m): return m.has_pose()), 5.0), "both rigs driven")
	await wait_frames(20) # past the few passes a new setup holds still before its job is handed over
	return pair


## Local bone poses of both rigs of the pair in the same update of the (stopped) stream: equal bit
## for bit, and really moved by the performer.
func check_same_pose(pair: Array, what: String) -> void:
	var skeleton: Skeleton3D = pair[0].get_parent()
	var other: Skeleton3D = pair[1].get_parent()
	# Both in the same render frame (a script may move the root between frames).
	var a := {}
	var b := {}
	for attempt in 5:
		var captured: Array = await capture_both(skeleton, other)
		a = captured[0]
		b = captured[1]
		if captured[2] == captured[3]:
			break
	var differing := []
	var moved := 0
	for i in a.size():
		if a[i][1] != b[i][1]:
			differing.append(skeleton.get_bone_name(i))
		var rest := skeleton.get_bone_rest(i).basis.get_rotation_quaternion()
		if not a[i][1].basis.get_rotation_quaternion().is_equal_approx(rest):
			moved += 1
	check(differing.is_empty(), "%s: the same local poses from either thread (differing: %s)" % [what, str(differing)])
	check(moved >= 10, "%s: the performer moves the rig (%d bones off their rest)" % [what, moved])


## The local poses of two skeletons as their next updates left them, and the frames of those updates.
func capture_both(first: Skeleton3D, second: Skeleton3D) -> Array:
	var out := [{}, {}, -1, -2]
	var grab := func(index: int, skeleton: Skeleton3D):
		if out[index].is_empty():
			for i in skeleton.get_bone_count():
				out[index][i] = [skeleton.get_bone_global_pose(i), skeleton.get_bone_pose(i)]
			out[index + 2] = Engine.get_process_frames()
	var grab_first := grab.bind(0, first)
	var grab_second := grab.bind(1, second)
	await wait_frames(2)
	first.skeleton_updated.connect(grab_first)
	second.skeleton_updated.connect(grab_second)
	await wait_until(func(): return not out[0].is_empty() and not out[1].is_empty(), 3.0)
	first.skeleton_updated.disconnect(grab_first)
	second.skeleton_updated.disconnect(grab_second)
	return out


func test_same_pose_from_either_thread_one_retarget_per_stream_frame() -> void:
	for profile in [false, true]:
		var what := "profile rig (Root above Hips)" if profile else "Axis rig"
		var receiver := make_receiver()
		var pair := await rig_pair(receiver, profile)
		var retargets_before := retargets(receiver)
		var frames_before := stream_frames(receiver)
		await wait_frames(30)
		var done := retargets(receiver) - retargets_before
		var frames := stream_frames(receiver) - frames_before
		print("  %s: %d stream frames, %d retargets on the receive thread" % [what, frames, done])
		check(frames > 10, "%s: the stream runs" % what)
		# Only the threaded rig, once per stream frame (a frame may land between the two reads).
		check(abs(done - frames) <= 2, "%s: %d retargets for %d stream frames" % [what, done, frames])
		check(pair[0].is_retargeted_on_receive_thread(), "%s: the first rig's pose came from the receive thread" % what)
		check(not pair[1].is_retargeted_on_receive_thread(), "%s: the second rig's from the main thread" % what)
		receiver.stop() # the last frame stays: both rigs show it
		await check_same_pose(pair, what)
		receiver.queue_free()
		for m in pair:
			m.get_parent().queue_free()
		await wait_frames(2)


func test_a_moving_root_keeps_the_work_on_the_main_thread() -> void:
	var receiver := make_receiver()
	var pair := await rig_pair(receiver, true)
	var skeletons: Array[Skeleton3D] = [pair[0].get_parent(), pair[1].get_parent()]
	var root := skeletons[0].find_bone("Root")
	check(await retargets_over(receiver, 10) > 0, "a still root: the receive thread retargets")
	# An animation turning the root every frame, before the modification pass.
	var angle := [0.0]
	var turn := func():
		angle[0] += 0.05
		for s in skeletons:
			s.set_bone_pose_rotation(root, Quaternion(Vector3.UP, angle[0]))
	get_tree().process_frame.connect(turn)
	await wait_frames(3)
	check_eq(await retargets_over(receiver, 30), 0, "a root turning every frame: nothing retargeted on the receive thread")
	check(not pair[0].is_retargeted_on_receive_thread(), "a root turning every frame: the main thread's pose")
	receiver.stop()
	await check_same_pose(pair, "turning root")
	# The root holds still again: after a few passes the receive thread takes over again, with the
	# root where the animation left it.
	get_tree().process_frame.disconnect(turn)
	receiver.start()
	await wait_frames(20)
	check(await retargets_over(receiver, 10) > 0, "the root still again: the receive thread retargets again")
	receiver.stop()
	await check_same_pose(pair, "root turned, then still")
	var hips := skeletons[0].find_bone("Hips")
	var hips_global := skeletons[0].get_bone_global_pose(hips).basis.get_rotation_quaternion()
	var root_turn := Quaternion(Vector3.UP, angle[0])
	check(angle_deg(skeletons[0].get_bone_global_pose(root).basis.get_rotation_quaternion(), root_turn) < 0.01,
			"the root keeps the animation's turn")
	check(hips_global.is_finite(), "hips posed")


func test_delay_switch_and_freeing_stop_the_receive_thread_work() -> void:
	var receiver := make_receiver()
	var skeleton := Rigs.axis_rig()
	add_child(skeleton)
	var mocap := MocapSkeleton.new()
	mocap.auto_map(skeleton)
	var modifier := add_modifier(skeleton, receiver, mocap)
	check(await wait_until(func(): return modifier.has_pose(), 5.0), "driven")
	await wait_frames(20)
	check(await retargets_over(receiver, 10) > 0, "default: retargeted on the receive thread")
	# The filter runs there too, on every stream frame.
	mocap.filter_enabled = true
	await wait_frames(20)
	check(await retargets_over(receiver, 10) > 0, "filtered: still on the receive thread")
	# Interpolation resamples at render time: the main thread's work.
	mocap.interpolation_delay = 0.05
	await wait_frames(3)
	check_eq(await retargets_over(receiver, 20), 0, "an interpolation delay: nothing on the receive thread")
	check(modifier.has_pose(), "still driven with a delay")
	mocap.interpolation_delay = 0.0
	await wait_frames(20)
	modifier.retarget_on_receive_thread = false
	await wait_frames(3)
	check_eq(await retargets_over(receiver, 20), 0, "switched off: nothing on the receive thread")
	modifier.retarget_on_receive_thread = true
	await wait_frames(20)
	check(await retargets_over(receiver, 10) > 0, "switched on again")
	# An inactive modifier takes no poses: after a quarter second the receive thread skips it.
	modifier.active = false
	await get_tree().create_timer(0.4).timeout
	check_eq(await retargets_over(receiver, 20), 0, "an inactive modifier: nothing on the receive thread")
	modifier.active = true
	await wait_frames(5)
	check(await retargets_over(receiver, 10) > 0 and modifier.has_pose(), "active again: retargeted there again")
	modifier.queue_free()
	await wait_frames(3)
	check_eq(await retargets_over(receiver, 20), 0, "a freed modifier: nothing on the receive thread")


## The receiver node replaced by another at the same path (deleted, a new one added) while a rig
## is retargeted on the old one's thread: the rig's number belongs to the old receiver's table, and
## must not be read from the new one's, where another modifier may hold it.
func test_a_replaced_receiver_is_asked_for_a_rig_of_its_own() -> void:
	var receiver := make_receiver()
	receiver.simulator_avatars = 2
	receiver.name = "Rx"
	var pair := await rig_pair(receiver, false)
	check(pair[0].is_retargeted_on_receive_thread(), "on the first receiver's thread")
	remove_child(receiver)
	receiver.free()
	var replacement := make_receiver()
	replacement.simulator_avatars = 2
	replacement.name = "Rx"
	check_eq(pair[0].get_path_to(replacement), pair[0].receiver, "the same path names the new receiver")
	# Another rig, on the other avatar, takes the first rig of the new receiver's table.
	var other := Rigs.axis_rig()
	add_child(other)
	var mocap := MocapSkeleton.new()
	mocap.hips_mode = MocapSkeleton.HIPS_ON
	mocap.auto_map(other)
	var other_modifier := add_modifier(other, replacement, mocap)
	other_modifier.avatar_index = 1
	check(await wait_until(func(): return other_modifier.is_retargeted_on_receive_thread(), 5.0),
			"the other avatar's rig on the new receiver's thread")
	check(await wait_until(func(): return pair[0].is_retargeted_on_receive_thread(), 5.0),
			"the first rig on the new receiver's thread")
	replacement.stop()
	await check_same_pose(pair, "after the receiver was replaced")


## A restarted receiver (another port: a new session) with nothing coming yet: neither rig shows
## the last session's pose, whichever thread retargeted it.
func test_a_restarted_receiver_shows_no_pose_of_its_last_session() -> void:
	var receiver := make_receiver()
	var pair := await rig_pair(receiver, false)
	check(pair[0].is_retargeted_on_receive_thread(), "on the receive thread before the restart")
	receiver.port = 1 # nothing listens there
	receiver.simulate = false # restarts the receiver
	await wait_frames(10)
	check(receiver.is_running(), "restarted")
	check(not pair[1].has_pose(), "the main thread's rig has no frame of the new session")
	check(not pair[0].has_pose(), "nor has the receive thread's")
