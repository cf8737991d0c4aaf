# Benchmark (printed, not asserted: machines are noisy): main-thread µs per driven skeleton per
# render frame for 1, 8 and 32 rigs of 59 bones, each following its own avatar of a 120 Hz
# simulator stream, with the main loop at 60 fps: the skeleton update (modifier + pose) timed
# around Skeleton3D's own update notification, against a baseline in the same process (the same
# skeletons with the modifiers inactive). Run through tests/godot/run.sh after `scons tests`, it
# also counts heap allocations per frame (tests/godot/alloc_counter, preloaded).
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")
const SAMPLE_FRAMES := 120

var saved_max_fps := 0


func _enter_tree() -> void:
	saved_max_fps = Engine.max_fps


func _exit_tree() -> void:
	Engine.max_fps = saved_max_fps


## Heap allocations so far, [main thread, other threads], when run.sh preloaded the counter
## (tests/godot/alloc_counter), else empty.
func allocations() -> PackedInt64Array:
	var path := OS.get_environment("AXIS_ALLOC_COUNTER")
	var file := FileAccess.open(path, FileAccess.READ) if not path.is_empty() else null
	if file == null:
		return PackedInt64Array()
	return PackedInt64Array([file.get_64(), file.get_64()])


## Median over `frames` render frames of the time to update every skeleton once (the
## notification Skeleton3D runs each frame: modifiers, then the pose), in µs. The median, because
## a shared machine preempts some frames.
func median_update_us(skeletons: Array[Skeleton3D], frames: int) -> float:
	var samples := PackedFloat64Array()
	samples.resize(frames) # before the window: the static memory delta is the frames' own
	for i in frames:
		await get_tree().process_frame
		var start := Time.get_ticks_usec()
		for s in skeletons:
			s.notification(Skeleton3D.NOTIFICATION_UPDATE_SKELETON)
		samples[i] = float(Time.get_ticks_usec() - start)
	samples.sort()
	return samples[frames / 2]


func measure(rigs: int) -> Dictionary:
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	receiver.simulator_rate = 120
	receiver.simulator_avatars = rigs
	add_child(receiver)
	var modifiers: Array[AxisMocapModifier3D] = []
	var skeletons: Array[Skeleton3D] = []
	for i in rigs:
		var skeleton := Rigs.axis_rig()
		add_child(skeleton)
		var mocap := MocapSkeleton.new()
		mocap.hips_mode = MocapSkeleton.HIPS_ON
		mocap.auto_map(skeleton)
		var modifier := AxisMocapModifier3D.new()
		modifier.mocap_skeleton = mocap
		modifier.avatar_index = i
		skeleton.add_child(modifier)
		modifier.receiver = modifier.get_path_to(receiver)
		modifiers.append(modifier)
		skeletons.append(skeleton)
	var ready := await wait_until(func(): return modifiers.all(func(m): return m.has_pose()), 10.0)
	check(ready, "%d rigs driven" % rigs)
	await wait_frames(30) # warm up
	var decodes_before: int = receiver.get_stats()["pose_decodes"]
	var main_decodes_before: int = receiver.get_stats()["main_thread_pose_decodes"]
	var rig_retargets_before: int = receiver.get_stats().get("receive_thread_retargets", 0)
	var memory_before := OS.get_static_memory_usage()
	var allocations_before := allocations()
	var driven := await median_update_us(skeletons, SAMPLE_FRAMES)
	var allocations_driven := allocations()
	var memory_after := OS.get_static_memory_usage()
	var stats: Dictionary = receiver.get_stats()
	var decodes: int = stats["pose_decodes"] - decodes_before
	var main_decodes: int = stats["main_thread_pose_decodes"] - main_decodes_before
	var rig_retargets: int = stats.get("receive_thread_retargets", 0) - rig_retargets_before
	var own := 0.0
	for m in modifiers:
		own += m.get_process_time_usec()
	own /= rigs
	for m in modifiers:
		m.active = false
	await wait_frames(5)
	var allocations_inactive_before := allocations()
	var baseline := await median_update_us(skeletons, SAMPLE_FRAMES)
	var allocations_inactive := allocations()
	# Per render frame: on the main thread, the driven window's allocations beyond the inactive
	# window's (the engine's own and the harness's are the same in both), i.e. what driving the
	# rigs allocates there; on the other threads (receive thread, simulator), all of the driven
	# window's.
	var extra := [NAN, NAN]
	if allocations_before.size() == 2 and allocations_inactive.size() == 2:
		var driven_count := allocations_driven[0] - allocations_before[0]
		var inactive_count := allocations_inactive[0] - allocations_inactive_before[0]
		extra[0] = float(driven_count - inactive_count) / SAMPLE_FRAMES
		extra[1] = float(allocations_driven[1] - allocations_before[1]) / SAMPLE_FRAMES
	receiver.queue_free()
	for s in skeletons:
		s.queue_free()
	await wait_frames(3)
	return {"driven": driven, "baseline": baseline, "per_skeleton": (driven - baseline) / rigs,
			"static_memory_delta": memory_after - memory_before, "decodes_per_frame": float(decodes) / SAMPLE_FRAMES,
			"main_thread_decodes_per_frame": float(main_decodes) / SAMPLE_FRAMES, "modifier_us": own,
			"rig_retargets_per_frame": float(rig_retargets) / SAMPLE_FRAMES, "allocations": extra}


func test_bench_us_per_driven_skeleton() -> void:
	Engine.max_fps = 60
	print("  main-thread cost per render frame (59-bone rigs, 120 Hz, max_fps 60):")
	for rigs in [1, 8, 32]:
		var r: Dictionary = await measure(rigs)
		print("  %2d rigs: %.1f µs/frame driven, %.1f µs/frame inactive -> %.2f µs per driven skeleton, of which the modifier's own pass %.2f µs; %.2f decodes/frame (%.2f on the main thread), %.2f retargets/frame on the receive thread; Godot static memory delta %d bytes" %
				[rigs, r["driven"], r["baseline"], r["per_skeleton"], r["modifier_us"], r["decodes_per_frame"], r["main_thread_decodes_per_frame"], r["rig_retargets_per_frame"], r["static_memory_delta"]])
		var extra: Array = r["allocations"]
		if is_nan(extra[0]):
			print("      heap allocations not counted (run through tests/godot/run.sh after `scons tests`)")
		else:
			print("      heap allocations per render frame: main thread %.2f beyond the inactive rigs', other threads %.2f" % extra)


# A prop's update (the receiver hands each registered AxisMocapProp3D its body of the feed's
# newest frame, nothing copied): main-thread heap allocations per render frame with 16 props
# following a 120 Hz stick, beyond the same receiver with the props out of the tree.
func test_bench_prop_update_allocations() -> void:
	Engine.max_fps = 60
	var receiver := AxisMocapReceiver.new()
	receiver.simulate = true
	receiver.simulator_rate = 120
	receiver.simulator_prop = true
	add_child(receiver)
	var props: Array[AxisMocapProp3D] = []
	for i in 16:
		var prop := AxisMocapProp3D.new()
		add_child(prop)
		prop.receiver = prop.get_path_to(receiver)
		props.append(prop)
	check(await wait_until(func(): return props.all(func(p): return p.is_tracking()), 10.0), "16 props tracked")
	await wait_frames(30) # warm up
	var with_props_before := allocations()
	var moved_from := props[0].transform
	await wait_frames(SAMPLE_FRAMES)
	var with_props := allocations()
	check(props[0].transform != moved_from, "the props moved during the window")
	for p in props:
		remove_child(p)
	await wait_frames(5)
	var without_before := allocations()
	await wait_frames(SAMPLE_FRAMES)
	var without := allocations()
	for p in props:
		p.free()
	receiver.queue_free()
	await wait_frames(3)
	if with_props.size() != 2 or without.size() != 2:
		print("  prop update: heap allocations not counted (run through tests/godot/run.sh after `scons tests`)")
		return
	var extra := float((with_props[0] - with_props_before[0]) - (without[0] - without_before[0])) / SAMPLE_FRAMES
	print("  prop update: %.2f main-thread heap allocations per render frame for 16 props beyond none (%d with, %d without, over %d frames each)"
			% [extra, with_props[0] - with_props_before[0], without[0] - without_before[0], SAMPLE_FRAMES])
	# A per-frame allocation in any prop's update would show as 16 or more per frame.
	check(extra < 1.0, "a prop's update allocates nothing per frame (%.2f per frame for 16 props)" % extra)
