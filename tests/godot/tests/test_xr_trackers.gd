# AxisMocapReceiver's XR trackers (docs/xr_trackers.md): XRBodyModifier3D against
# AxisMocapModifier3D, XRHandModifier3D against the stream, lifecycle, names, XRNode3D.
extends "res://test_case.gd"

const Rigs := preload("res://rigs.gd")

const SIM_RATE := 8 # Hz: a new pose every few frames, so most frames see a settled stream

var receiver: AxisMocapReceiver
var servers: Array[int] = []
var server_connections: Array = []
## The newest frame index as this node's _process saw it; the receiver (a child) processes after.
var index_at_process := -1


func _process(_delta: float) -> void:
	index_at_process = newest_index(receiver)


func _exit_tree() -> void:
	for pid in servers:
		OS.kill(pid)
	# Connections to the XRServer singleton outlive this node unless undone.
	for connection in server_connections:
		XRServer.disconnect(connection[0], connection[1])


## Collects the tracker names an XRServer signal reports.
func record_xr_server_signal(signal_name: StringName) -> Array:
	var names: Array = []
	var collect := func(tracker_name: StringName, _type: int) -> void:
		names.append(String(tracker_name))
	XRServer.connect(signal_name, collect)
	server_connections.append([signal_name, collect])
	return names


func newest_index(r: AxisMocapReceiver) -> int:
	if r == null:
		return -1
	var avatars := r.get_avatars()
	return int(avatars[0]["last_frame_index"]) if avatars.size() > 0 else -1


func make_receiver(rate: int = SIM_RATE) -> AxisMocapReceiver:
	var r := AxisMocapReceiver.new()
	r.simulate = true
	r.simulator_rate = rate
	return r


## The simulating receiver and a profile rig it drives through AxisMocapModifier3D, once the
## avatar's body tracker is published; returns the rig.
func start_axis_rig() -> Skeleton3D:
	receiver = make_receiver()
	add_child(receiver)
	var axis_rig := Rigs.profile_rig("AxisRig")
	add_child(axis_rig)
	add_axis_modifier(axis_rig)
	check(await wait_until(func(): return receiver.get_xr_tracker_name(0) != ""), "body tracker published")
	return axis_rig


func add_axis_modifier(skeleton: Skeleton3D) -> MocapSkeleton:
	var mocap := MocapSkeleton.new()
	mocap.auto_map(skeleton)
	add_modifier(skeleton, receiver, mocap)
	return mocap


## Calls `grab(skeleton)` inside every skeleton_updated (after the modifiers, before the poses are
## restored) and keeps what it returns with the frame indices around it; returns the list.
func sample(skeleton: Skeleton3D, grab: Callable) -> Array:
	var out: Array = []
	var record := func() -> void:
		var entry := {"frame": Engine.get_process_frames(), "before": index_at_process}
		entry["data"] = grab.call(skeleton)
		entry["after"] = newest_index(receiver)
		out.append(entry)
	skeleton.skeleton_updated.connect(record)
	return out


## Pairs of samples from the same engine frame in which no stream frame arrived between this node's
## _process and the later capture: both paths then saw the same stream frame.
func settled_pairs(a: Array, b: Array) -> Array:
	var by_frame := {}
	for s in b:
		by_frame[s["frame"]] = s
	var pairs: Array = []
	for s in a:
		var t: Dictionary = by_frame.get(s["frame"], {})
		if t.is_empty() or s["before"] < 0:
			continue
		if s["before"] == s["after"] and t["before"] == s["before"] and t["after"] == s["before"]:
			pairs.append([s, t])
	return pairs


func world_rotations(skeleton: Skeleton3D) -> Array[Quaternion]:
	var out: Array[Quaternion] = []
	var base := skeleton.global_transform.basis.get_rotation_quaternion()
	for i in skeleton.get_bone_count():
		out.append(base * skeleton.get_bone_global_pose(i).basis.get_rotation_quaternion())
	return out


func test_body_modifier_matches_axis_modifier_within_one_degree() -> void:
	var axis_rig := await start_axis_rig()
	var tracker_name := receiver.get_xr_tracker_name(0)
	var node := XRNode3D.new()
	node.tracker = tracker_name
	add_child(node)
	var xr_rig := Rigs.profile_rig("XrRig")
	node.add_child(xr_rig)
	var body := XRBodyModifier3D.new()
	body.body_tracker = tracker_name
	xr_rig.add_child(body)

	var grab := func(s: Skeleton3D): return world_rotations(s)
	var axis_samples := sample(axis_rig, grab)
	var xr_samples := sample(xr_rig, grab)
	var enough := func() -> bool:
		var seen := {}
		for pair in settled_pairs(axis_samples, xr_samples):
			seen[pair[0]["before"]] = true
		return seen.size() >= 24
	await wait_until(enough, 30.0)
	var pairs := settled_pairs(axis_samples, xr_samples)
	var distinct := {}
	var max_error := PackedFloat64Array()
	max_error.resize(axis_rig.get_bone_count())
	var moved := 0.0
	for pair in pairs:
		distinct[pair[0]["before"]] = true
		var a: Array = pair[0]["data"]
		var x: Array = pair[1]["data"]
		for i in range(1, a.size()): # Root is no performer bone (docs/xr_trackers.md)
			max_error[i] = maxf(max_error[i], angle_deg(a[i], x[i]))
			moved = maxf(moved, angle_deg(a[i], axis_rig.get_bone_global_rest(i).basis.get_rotation_quaternion()))
	check(distinct.size() >= 24, "compared %d distinct stream frames (%d samples)" % [distinct.size(), pairs.size()])
	check(moved > 20.0, "the poses are varied (a bone turned %.1f° from its rest)" % moved)
	var report := PackedStringArray()
	var worst := 0.0
	for i in range(1, max_error.size()):
		report.append("%s %.4f" % [axis_rig.get_bone_name(i), max_error[i]])
		worst = maxf(worst, max_error[i])
		check(max_error[i] < 1.0, "%s: XRBodyModifier3D differs from AxisMocapModifier3D by %.4f°"
				% [axis_rig.get_bone_name(i), max_error[i]])
	print("XR body vs AxisMocapModifier3D over %d stream frames, max per-bone world rotation error (deg): %s"
			% [distinct.size(), ", ".join(report)])
	print("XR body vs AxisMocapModifier3D: worst bone %.4f°" % worst)


## For each body joint the tracker marks valid: whether one of the first `bone_count` bones of
## `skeleton` sits on it, i.e. has the joint's transform relative to the root joint as its
## skeleton-space pose (XRBodyModifier3D sets each bone to parent joint^-1 * joint, the Root bone to
## the root joint). Returns [valid joints, joints with a bone on them].
static func joints_on_bones(skeleton: Skeleton3D, tracker: XRBodyTracker, bone_count: int) -> Array[int]:
	var valid := XRBodyTracker.JOINT_FLAG_POSITION_VALID | XRBodyTracker.JOINT_FLAG_ORIENTATION_VALID
	var root := tracker.get_joint_transform(XRBodyTracker.JOINT_ROOT).affine_inverse()
	var counts: Array[int] = [0, 0]
	for j in XRBodyTracker.JOINT_MAX:
		if tracker.get_joint_flags(j) & valid != valid:
			continue
		counts[0] += 1
		var expected := root * tracker.get_joint_transform(j)
		for b in bone_count:
			var pose := skeleton.get_bone_global_pose(b)
			if pose.origin.distance_to(expected.origin) < 1e-4 \
					and pose.basis.get_rotation_quaternion().angle_to(expected.basis.get_rotation_quaternion()) < deg_to_rad(0.1):
				counts[1] += 1
				break
	return counts


## The demo's XR mannequin rig (rigs.gd's xr_body_rig()) has a bone for every joint the body tracker
## publishes, so XRBodyModifier3D finds them all (it warns for each joint it has no bone for) and
## shows the finger tips, metacarpals, palms and head tip the receiver publishes. Its first bones
## are SkeletonProfileHumanoid's, which alone leave some of those joints without a bone.
func test_xr_body_rig_has_a_bone_on_every_published_joint() -> void:
	receiver = make_receiver()
	add_child(receiver)
	check(await wait_until(func(): return receiver.get_xr_tracker_name(0) != ""), "body tracker published")
	var tracker := XRServer.get_tracker(receiver.get_xr_tracker_name(0)) as XRBodyTracker
	if not check(tracker != null, "XRServer has the body tracker"):
		return
	var rig := Rigs.xr_body_rig("XrBodyRig")
	add_child(rig)
	var body := XRBodyModifier3D.new()
	body.body_tracker = tracker.name
	rig.add_child(body)
	var profile_bones := SkeletonProfileHumanoid.new().bone_size
	var grab := func(s: Skeleton3D):
		return [joints_on_bones(s, tracker, s.get_bone_count()), joints_on_bones(s, tracker, profile_bones)]
	var samples := sample(rig, grab)
	await wait_until(func(): return samples.size() >= 5, 20.0)
	if not check(samples.size() >= 5, "samples (%d)" % samples.size()):
		return
	for entry in samples:
		var all: Array[int] = entry["data"][0]
		var profile: Array[int] = entry["data"][1]
		check_eq(all[0], XRBodyTracker.JOINT_MAX, "the tracker publishes every body joint")
		check_eq(all[1], all[0], "a bone on each of the %d published joints" % all[0])
		check(profile[1] < all[0], "the profile's bones alone cover %d of them" % profile[1])
	print("XR body rig: %d bones on %d joints; the profile's %d bones on %d"
			% [rig.get_bone_count(), samples[0]["data"][0][1], profile_bones, samples[0]["data"][1][1]])


func test_hand_modifier_curls_fingers_like_the_stream() -> void:
	receiver = make_receiver()
	add_child(receiver)
	check(await wait_until(func(): return receiver.get_xr_tracker_name(0, AxisMocapReceiver.XR_TRACKER_LEFT_HAND) != ""),
			"left hand tracker published")
	var hand_name := receiver.get_xr_tracker_name(0, AxisMocapReceiver.XR_TRACKER_LEFT_HAND)
	var tracker := XRServer.get_tracker(hand_name) as XRHandTracker
	check(tracker != null, "XRServer has %s as an XRHandTracker" % hand_name)
	if tracker == null:
		return
	check_eq(tracker.hand, XRPositionalTracker.TRACKER_HAND_LEFT, "tracker hand")
	var rig := Rigs.profile_rig("HandRig")
	add_child(rig)
	var hand := XRHandModifier3D.new()
	hand.hand_tracker = hand_name # before entering the tree: the modifier reads the hand side then
	rig.add_child(hand)
	# The finger bones and the Axis bones that drive them and their parents (auto_map's choice).
	var mocap := MocapSkeleton.new()
	mocap.auto_map(rig)
	var names := AxisMocapReceiver.get_bone_names(AxisMocapReceiver.SKELETON_AXIS_STUDIO)
	var driver := {}
	for s in names.size():
		var target := mocap.get_target_bone(names[s])
		if target != "":
			driver[rig.find_bone(target)] = s
	var fingers: Array[int] = []
	for i in rig.get_bone_count():
		var n := rig.get_bone_name(i)
		if n.begins_with("Left") and (n.contains("Thumb") or n.contains("Index") or n.contains("Middle")
				or n.contains("Ring") or n.contains("Little")):
			fingers.append(i)
	check_eq(fingers.size(), 15, "left finger bones in the profile")
	var grab := func(s: Skeleton3D):
		var locals := {}
		var expected := {}
		for b in fingers:
			locals[b] = s.get_bone_pose(b).basis.get_rotation_quaternion()
			var p := s.get_bone_parent(b)
			var sb: Quaternion = receiver.get_bone_global_transform(0, driver[b]).basis.get_rotation_quaternion()
			var sp: Quaternion = receiver.get_bone_global_transform(0, driver[p]).basis.get_rotation_quaternion()
			var gb := s.get_bone_global_rest(b).basis.get_rotation_quaternion()
			var gp := s.get_bone_global_rest(p).basis.get_rotation_quaternion()
			# The performer's rotation of this finger bone relative to its parent, on the rig's rests.
			expected[b] = (sp * gp).inverse() * (sb * gb)
		return [locals, expected]
	var samples := sample(rig, grab)
	await wait_until(func(): return settled_pairs(samples, samples).size() >= 10, 20.0)
	var pairs := settled_pairs(samples, samples)
	check(pairs.size() >= 10, "settled samples (%d)" % pairs.size())
	var max_error := 0.0
	var max_curl := 0.0
	var curl_error := 0.0
	for pair in pairs:
		var locals: Dictionary = pair[0]["data"][0]
		var expected: Dictionary = pair[0]["data"][1]
		for b in fingers:
			var rest := rig.get_bone_rest(b).basis.get_rotation_quaternion()
			max_error = maxf(max_error, angle_deg(locals[b], expected[b]))
			var curl := angle_deg(locals[b], rest)
			max_curl = maxf(max_curl, curl)
			curl_error = maxf(curl_error, absf(curl - angle_deg(expected[b], rest)))
	print("XR hand: max finger local rotation error %.4f°, curl error %.4f°, largest curl %.1f°"
			% [max_error, curl_error, max_curl])
	check(max_error < 1.0, "finger bones follow the stream (max error %.4f°)" % max_error)
	check(curl_error < 1.0, "finger curl matches the stream (max error %.4f°)" % curl_error)
	check(max_curl > 5.0, "the fingers are curled (%.1f°)" % max_curl)


func test_xr_node_follows_the_root() -> void:
	receiver = make_receiver(4)
	add_child(receiver)
	check(await wait_until(func(): return receiver.get_xr_tracker_name(0) != ""), "body tracker published")
	var node := XRNode3D.new()
	node.tracker = receiver.get_xr_tracker_name(0)
	add_child(node)
	var compared := {}
	var deadline := Time.get_ticks_msec() + 15000
	while compared.size() < 8 and Time.get_ticks_msec() < deadline:
		# Resumes before this frame's _process: index_at_process is from the previous frame, read
		# before the receiver published. Unchanged since then (before and after reading the hips)
		# means the node shows the pose of the newest frame.
		await get_tree().process_frame
		var before := index_at_process
		var hips := receiver.get_bone_global_transform(0, 0)
		if before < 0 or newest_index(receiver) != before or compared.has(before):
			continue
		var t := node.transform
		check(t.origin.distance_to(Vector3(hips.origin.x, 0, hips.origin.z)) < 1e-4,
				"XRNode3D at the hips on the floor: %s vs hips %s" % [t.origin, hips.origin])
		check(t.basis.y.distance_to(Vector3.UP) < 1e-4, "XRNode3D stays upright (%s)" % t.basis.y)
		var forward := hips.basis.z
		var heading := Vector3(forward.x, 0, forward.z).normalized()
		check(t.basis.z.angle_to(heading) < deg_to_rad(5.0), "XRNode3D faces the hips' heading")
		check(node.get_has_tracking_data(), "XRNode3D has tracking data")
		compared[before] = true
	check(compared.size() >= 8, "compared %d frames" % compared.size())


func test_names_are_unique_across_two_receivers() -> void:
	receiver = make_receiver()
	var second := make_receiver()
	add_child(receiver)
	add_child(second)
	check(await wait_until(func(): return receiver.get_xr_tracker_name(0) != "" and second.get_xr_tracker_name(0) != ""),
			"both receivers published")
	var names := {}
	for r in [receiver, second]:
		for t in [AxisMocapReceiver.XR_TRACKER_BODY, AxisMocapReceiver.XR_TRACKER_LEFT_HAND, AxisMocapReceiver.XR_TRACKER_RIGHT_HAND]:
			var n: String = r.get_xr_tracker_name(0, t)
			check(not names.has(n), "tracker name %s is unique" % n)
			names[n] = true
			check(XRServer.get_tracker(n) != null, "XRServer has %s" % n)
	# Both simulators call their performer chr00: whichever appeared first has the plain name.
	var avatar: String = receiver.get_avatars()[0]["name"]
	var bodies := [receiver.get_xr_tracker_name(0), second.get_xr_tracker_name(0)]
	bodies.sort()
	check_eq(bodies, ["/axis/" + avatar, "/axis/%s_2" % avatar], "default body names")
	var first_hand := receiver.get_xr_tracker_name(0, AxisMocapReceiver.XR_TRACKER_RIGHT_HAND)
	check(first_hand.begins_with(receiver.get_xr_tracker_name(0) + "/right_hand"), "hand named after its body: %s" % first_hand)
	# A prefix of its own renames the trackers at once.
	var old_name := second.get_xr_tracker_name(0)
	second.xr_tracker_prefix = "/stage2"
	check_eq(second.get_xr_tracker_name(0), "/stage2/" + avatar, "renamed with the prefix")
	check(XRServer.get_tracker(old_name) == null, "the old name is gone")
	check(XRServer.get_tracker("/stage2/" + avatar) != null, "the new name is registered")
	# Off removes them; on brings them back.
	second.publish_xr_trackers = false
	check_eq(second.get_xr_tracker_name(0), "", "no trackers when publishing is off")
	check(XRServer.get_tracker("/stage2/" + avatar) == null, "removed from the XRServer")
	second.publish_xr_trackers = true
	check_eq(second.get_xr_tracker_name(0), "/stage2/" + avatar, "published again")


func test_lifecycle_appears_goes_stale_and_is_removed() -> void:
	if not FileAccess.file_exists(cli()):
		skip("bin/axis-mocap is not built")
		return
	receiver = AxisMocapReceiver.new()
	receiver.transport = AxisMocapReceiver.TRANSPORT_UDP
	receiver.port = 0
	receiver.stale_timeout = 2.0 # stale after 1 s, lost after 2 s
	var added := record_xr_server_signal(&"tracker_added")
	var removed := record_xr_server_signal(&"tracker_removed")
	add_child(receiver)
	check(receiver.is_running(), "UDP receiver bound")
	var port: int = receiver.get_stats()["bound_port"]
	var pid := OS.create_process(cli(), PackedStringArray(["serve", "--udp", "127.0.0.1:%d" % port, "--rate", "60",
			"--names", "xr_performer"]))
	check(pid > 0, "serve started")
	if pid <= 0:
		return
	servers.append(pid)
	check(await wait_until(func(): return receiver.get_xr_tracker_name(0) == "/axis/xr_performer", 10.0),
			"body tracker named after the avatar")
	var body := XRServer.get_tracker("/axis/xr_performer") as XRBodyTracker
	check(body != null, "XRServer has the XRBodyTracker")
	if body == null:
		return
	var ours := added.filter(func(n: String): return n.begins_with("/axis/xr_performer"))
	check_eq(ours.size(), 3, "tracker_added for the body and both hands")
	check(await wait_until(func(): return body.has_tracking_data, 5.0), "has_tracking_data while streaming")
	check_eq(body.body_flags, XRBodyTracker.BODY_FLAG_UPPER_BODY_SUPPORTED | XRBodyTracker.BODY_FLAG_LOWER_BODY_SUPPORTED
			| XRBodyTracker.BODY_FLAG_HANDS_SUPPORTED, "body flags")
	var tracked := XRBodyTracker.JOINT_FLAG_ORIENTATION_VALID | XRBodyTracker.JOINT_FLAG_ORIENTATION_TRACKED \
			| XRBodyTracker.JOINT_FLAG_POSITION_VALID | XRBodyTracker.JOINT_FLAG_POSITION_TRACKED
	var estimated := XRBodyTracker.JOINT_FLAG_ORIENTATION_VALID | XRBodyTracker.JOINT_FLAG_POSITION_VALID
	check_eq(int(body.get_joint_flags(XRBodyTracker.JOINT_LEFT_UPPER_ARM)), tracked, "an Axis bone's joint is tracked")
	check_eq(int(body.get_joint_flags(XRBodyTracker.JOINT_LEFT_INDEX_FINGER_TIP)), estimated, "a finger tip is estimated")
	check_eq(int(body.get_joint_flags(XRBodyTracker.JOINT_HEAD_TIP)), estimated, "the head tip is estimated")
	check_eq(int(body.get_joint_flags(XRBodyTracker.JOINT_RIGHT_TOES)), estimated, "the toes are estimated")
	var hand := XRServer.get_tracker("/axis/xr_performer/right_hand") as XRHandTracker
	check(hand != null and hand.has_tracking_data, "the right hand tracker has data")
	if hand != null:
		check_eq(hand.hand_tracking_source, XRHandTracker.HAND_TRACKING_SOURCE_UNOBSTRUCTED, "hand tracking source")

	OS.kill(pid) # the stream stops; the receiver keeps running
	check(await wait_until(func(): return not body.has_tracking_data, 5.0), "has_tracking_data false once stale")
	check(XRServer.get_tracker("/axis/xr_performer") != null, "still registered while only stale")
	if hand != null:
		check(not hand.has_tracking_data, "the hand goes stale too")
		check_eq(hand.hand_tracking_source, XRHandTracker.HAND_TRACKING_SOURCE_NOT_TRACKED, "hand not tracked")
	check(await wait_until(func(): return XRServer.get_tracker("/axis/xr_performer") == null, 5.0),
			"removed once the avatar is lost")
	var gone := removed.filter(func(n: String): return n.begins_with("/axis/xr_performer"))
	check_eq(gone.size(), 3, "tracker_removed for the body and both hands")
	check_eq(receiver.get_xr_tracker_name(0), "", "no name once lost")


func test_stop_removes_the_trackers() -> void:
	receiver = make_receiver()
	add_child(receiver)
	check(await wait_until(func(): return receiver.get_xr_tracker_name(0) != ""), "published")
	var name := receiver.get_xr_tracker_name(0)
	receiver.stop()
	check(XRServer.get_tracker(name) == null, "stop() removes the body tracker")
	check(XRServer.get_tracker(name + "/left_hand") == null, "and the hands")
	receiver.start()
	check(await wait_until(func(): return XRServer.get_tracker(name) != null), "start() publishes again")


func demo_path(file: String) -> String:
	return ProjectSettings.globalize_path("res://").path_join("../../../demo_project").path_join(file).simplify_path()


func test_demo_xr_mannequin_follows_the_performer() -> void:
	var scene_path := demo_path("xr_mannequin.tscn")
	if not FileAccess.file_exists(scene_path):
		skip("demo_project/xr_mannequin.tscn not found at %s" % scene_path)
		return
	# The demo scene is outside this project: load a copy whose res:// paths point into demo_project/
	# (by path: the demo's UIDs mean nothing here).
	var text := FileAccess.get_file_as_string(scene_path)
	text = RegEx.create_from_string(' uid="uid://[a-z0-9]+"').sub(text, "", true)
	text = text.replace('path="res://', 'path="%s/' % demo_path(""))
	var copy := FileAccess.open("user://demo_xr_mannequin.tscn", FileAccess.WRITE)
	copy.store_string(text)
	copy.close()
	var scene := ResourceLoader.load("user://demo_xr_mannequin.tscn", "", ResourceLoader.CACHE_MODE_IGNORE) as PackedScene
	check(scene != null, "demo_project/xr_mannequin.tscn loads")
	if scene == null:
		return
	var axis_rig := await start_axis_rig()
	var mannequin := scene.instantiate()
	mannequin.set("tracker_name", StringName(receiver.get_xr_tracker_name(0)))
	add_child(mannequin)
	var xr_skeleton: Skeleton3D = mannequin.get("skeleton")
	check(xr_skeleton != null, "the mannequin has its skeleton")
	if xr_skeleton == null:
		return
	var grab := func(s: Skeleton3D): return world_rotations(s)
	var axis_samples := sample(axis_rig, grab)
	var xr_samples := sample(xr_skeleton, grab)
	await wait_until(func(): return settled_pairs(axis_samples, xr_samples).size() >= 5, 20.0)
	var pairs := settled_pairs(axis_samples, xr_samples)
	check(pairs.size() >= 5, "settled samples (%d)" % pairs.size())
	var worst := 0.0
	for pair in pairs:
		var a: Array = pair[0]["data"]
		var x: Array = pair[1]["data"]
		for i in range(1, a.size()):
			worst = maxf(worst, angle_deg(a[i], x[i]))
	check(worst < 1.0, "the demo's XR mannequin matches AxisMocapModifier3D (worst bone %.4f°)" % worst)
