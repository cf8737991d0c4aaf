<?xml version="1.0" encoding="UTF-8" ?>
<class name="AxisMocapReceiver" inherits="Node" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://raw.githubusercontent.com/godotengine/godot/master/doc/class.xsd">
	<brief_description>
		Receives live motion capture from Noitom Axis Studio (or the built-in simulator).
	</brief_description>
	<description>
		Connects to the BVH broadcast of Axis Studio (TCP client, or a bound UDP port) on a background thread, decodes every frame and keeps the newest one of each avatar. The main thread is never blocked by the network: [method start] returns at once, connection attempts and reconnects happen on the thread, and events (connection changes, avatars appearing or going stale, errors) are turned into signals in [method Node._process].
		It runs in the editor too, so an [AxisMocapModifier3D] can preview the performer live in the viewport. It stops when it leaves the scene tree (also when the editor closes the scene) and when it is freed.
		Set [member simulate] to stream a built-in procedural walk instead of connecting; this needs no Axis software and is what the tests use.
		Bone indices are those of [method get_bone_names] for the [member skeleton_kind]; transforms are in Godot units (metres) and Godot space (Y up, the performer facing +Z).
	</description>
	<tutorials>
	</tutorials>
	<methods>
		<method name="calibrate">
			<return type="int" />
			<param index="0" name="avatar" type="Variant" default="&quot;&quot;" />
			<param index="1" name="manual" type="bool" default="false" />
			<description>
				Asks Axis Studio to calibrate the performer ([code]CalibrateMotion[/code], [code]RunModel[/code] "Auto" or "Manual"). [param avatar] is an avatar index, an avatar name, or [code]""[/code] for Axis Studio's default. Returns the request id. Progress arrives through [signal calibration_progress], then a final [signal command_replied] with stage [code]"result"[/code].
			</description>
		</method>
		<method name="get_configuration_warnings" qualifiers="const">
			<return type="PackedStringArray" />
			<description>
				The configuration warnings the Scene dock shows for this node (port 0 or no host when not simulating); empty when the setup is complete. They are re-checked whenever one of their causes changes.
			</description>
		</method>
		<method name="get_avatars" qualifiers="const">
			<return type="Dictionary[]" />
			<description>
				Every avatar seen since [method start], active or lost, as dictionaries with the keys [code]index[/code] (int), [code]name[/code] (String), [code]active[/code] (bool, false once lost), [code]frames[/code] (int, frames of every kind), [code]latency_ms[/code] (float, age of the newest frame, -1 before any), then for the motion (BVH) stream [code]fps[/code] (float, frames per second over about the last second, 0 after a second without one), [code]frames_missing[/code] (int, gaps in the frame numbers), [code]jitter_ms[/code] (float, inter-arrival jitter) and [code]last_frame_index[/code] (int), and the same for the Calc stream: [code]calc_fps[/code], [code]calc_frames_missing[/code], [code]calc_jitter_ms[/code] and [code]calc_last_frame_index[/code]. Axis Studio sends BVH and Calc frames for the same avatar when both broadcasts are on; each kind is counted on its own, so a 60 Hz avatar reads 60 [code]fps[/code] and 60 [code]calc_fps[/code], and the two kinds' frame numbers never count as gaps of each other.
			</description>
		</method>
		<method name="get_bone_global_transform" qualifiers="const">
			<return type="Transform3D" />
			<param index="0" name="avatar" type="int" />
			<param index="1" name="bone" type="int" />
			<description>
				The bone's transform in the performer's space (forward kinematics of the newest frame): rotation and position in metres. Identity when that avatar has sent no BVH frame.
			</description>
		</method>
		<method name="get_bone_names" qualifiers="static">
			<return type="PackedStringArray" />
			<param index="0" name="skeleton_kind" type="int" enum="AxisMocapReceiver.SkeletonKind" />
			<description>
				The 59 joint names of that source skeleton, in stream order; a bone's index in this array is the [code]bone[/code] argument of the other methods.
			</description>
		</method>
		<method name="get_bone_parents" qualifiers="static">
			<return type="PackedInt32Array" />
			<param index="0" name="skeleton_kind" type="int" enum="AxisMocapReceiver.SkeletonKind" />
			<description>
				The parent index of each of the 59 joints ([code]-1[/code] for Hips), in the order of [method get_bone_names].
			</description>
		</method>
		<method name="get_bone_rest_offsets" qualifiers="static">
			<return type="PackedVector3Array" />
			<param index="0" name="skeleton_kind" type="int" enum="AxisMocapReceiver.SkeletonKind" />
			<description>
				The standard offset of each joint from its parent in metres, Godot space (for Hips, its height above the floor), used when the stream carries no displacement.
			</description>
		</method>
		<method name="get_bone_transform" qualifiers="const">
			<return type="Transform3D" />
			<param index="0" name="avatar" type="int" />
			<param index="1" name="bone" type="int" />
			<description>
				The bone's transform relative to its parent in the newest frame: rotation from the Euler channels in [member rotation_order], offset in metres (for Hips, its position in the world). Identity when that avatar has sent no BVH frame.
			</description>
		</method>
		<method name="get_calc_frame" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="avatar" type="int" />
			<description>
				The newest calculation ("Calc") frame of the avatar, one entry per body part: [code]sensor_quat[/code] and [code]bone_quat[/code] ([PackedVector4Array], quaternions as x, y, z, w), [code]gyro[/code], [code]accel[/code], [code]velocity[/code] and [code]position[/code] ([PackedVector3Array], in Axis units as sent), [code]lost[/code] ([PackedInt32Array]), plus [code]frame_index[/code] and [code]mask[/code] (the frame's field mask; absent for legacy frames). Legacy Axis Neuron calc frames are returned the same way. Empty when the avatar has sent none.
				This is the newest frame only: a script that calls it once per process frame, slower than the stream (a 60 Hz stream in a 30 fps game, or an editor redrawing 12 times a second), misses frames. To get every frame, open a Calc tap with [method open_calc_tap] and read it with [method AxisMocapCalcTap.take_frames] or [method AxisMocapCalcCsv.capture_calc_tap].
			</description>
		</method>
		<method name="get_grounded_bones" qualifiers="const">
			<return type="PackedInt32Array" />
			<param index="0" name="avatar" type="int" />
			<description>
				Bone indices (Axis Studio skeleton, see [method get_bone_names]) that the newest generation C frame lists as grounded (touching the floor), sorted. Empty when the frame carries no grounding data.
			</description>
		</method>
		<method name="get_rigid_bodies" qualifiers="const">
			<return type="Dictionary[]" />
			<param index="0" name="avatar" type="int" />
			<description>
				The props (rigid bodies) of the newest generation C frame of [param avatar], one Dictionary each: [code]id[/code], [code]status[/code] (raw; values unknown), [code]bone[/code] and [code]bone_name[/code] (the joint it is attached to, or -1 and [code]""[/code]), [code]position[/code] (metres), [code]rotation[/code] (normalised), [code]transform[/code] (in the space of [method get_bone_global_transform]) and [code]frame_index[/code]. Empty for generation A/B frames. See [AxisMocapProp3D].
			</description>
		</method>
		<method name="get_stats" qualifiers="const">
			<return type="Dictionary" />
			<description>
				Totals of this session: [code]running[/code], [code]connected[/code], [code]bytes[/code], [code]frames[/code], [code]resyncs[/code], [code]bytes_skipped[/code], [code]command_packets[/code], [code]decode_errors[/code], [code]connects[/code], [code]disconnects[/code], [code]record_overflows[/code], [code]event_overflows[/code], [code]avatars_dropped[/code], [code]avatar_slots_reused[/code] (slots of lost or silent avatars given to new ones), [code]senders_evicted[/code] (UDP senders beyond the 64 tracked at once), [code]thread_cpu_ms[/code] (CPU time of the network thread), [code]bound_port[/code] (UDP) and [code]pose_decodes[/code]: how many times a BVH frame was turned into a source pose (Euler angles to quaternions and forward kinematics). The network thread does that work once per BVH frame as the frames arrive, and every live consumer of an avatar (each [AxisMocapModifier3D], [method get_bone_transform], the XR trackers) shares that pose, so this grows with the stream rate, not with the number of consumers. [code]main_thread_pose_decodes[/code] counts the poses made on the main thread: those of recorded takes only. [code]calc_taps[/code] is the number of open Calc taps ([method open_calc_tap]; a freed handle closes its tap) and [code]calc_tap_frames[/code] the Calc frames copied into them since this node was created, one per tap a frame went to: it stops growing when no tap is open on a streaming avatar.
			</description>
		</method>
		<method name="get_timecode" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="avatar" type="int" />
			<description>
				The timecode of the newest BVH frame as [code]hour[/code], [code]minute[/code], [code]second[/code], [code]frame[/code] and [code]rate_code[/code]. Empty when the frame carries none.
			</description>
		</method>
		<method name="get_xr_tracker_name" qualifiers="const">
			<return type="String" />
			<param index="0" name="avatar" type="int" />
			<param index="1" name="tracker" type="int" enum="AxisMocapReceiver.XrTracker" default="0" />
			<description>
				The name under which the avatar's body tracker (or one of its hand trackers) is registered with [XRServer], for [member XRBodyModifier3D.body_tracker], [member XRHandModifier3D.hand_tracker] or [member XRNode3D.tracker]. Empty when the avatar has no trackers (unknown, lost, or [member publish_xr_trackers] is off). See [member xr_tracker_prefix] for how names are made.
			</description>
		</method>
		<method name="is_axis_recording" qualifiers="const">
			<return type="bool" />
			<description>
				True between Axis Studio's "record started" and "record stopped" notifications (see [signal axis_recording_changed]).
			</description>
		</method>
		<method name="is_running" qualifiers="const">
			<return type="bool" />
			<description>
				Whether the network thread (or the simulator) is running.
			</description>
		</method>
		<method name="is_source_connected" qualifiers="const">
			<return type="bool" />
			<description>
				TCP: connected to Axis Studio right now. UDP and simulator: running.
			</description>
		</method>
		<method name="open_calc_tap">
			<return type="AxisMocapCalcTap" />
			<param index="0" name="avatar" type="int" />
			<param index="1" name="capacity" type="int" default="512" />
			<description>
				Opens a lossless Calc tap on the avatar and returns its handle ([code]null[/code] on a bad argument). From now on, every Calc frame of that avatar the receiver takes in waits in the tap until [method AxisMocapCalcTap.take_frames] or [method AxisMocapCalcCsv.capture_calc_tap] takes it, however slowly the script runs: unlike [method get_calc_frame] and [signal calc_frame_received], which only see the newest frame. The tap holds up to [param capacity] frames between two takes (512: over 8 s at 60 Hz); beyond, the oldest are lost and counted in [method AxisMocapCalcTap.get_overflows]. The tap stays open across [method stop] and [method start] (frames of a stopped session are dropped at the next start) and closes when the handle is freed (its last reference dropped) or [method AxisMocapCalcTap.close] is called.
				[codeblock]
				var tap := receiver.open_calc_tap(0)  # keep it: dropping the handle closes the tap
				func _process(_delta):
				    for frame in tap.take_frames():  # every frame since the last call
				        print(frame.frame_index, " ", frame.accel[0])
				[/codeblock]
			</description>
		</method>
		<method name="resume_original_posture">
			<return type="int" />
			<param index="0" name="avatar" type="Variant" default="&quot;&quot;" />
			<description>
				Asks Axis Studio to resume the performer's original posture ([code]ResumeOriginalPosture[/code]). [param avatar] as in [method calibrate]. Returns the request id.
			</description>
		</method>
		<method name="start">
			<return type="bool" />
			<description>
				Starts receiving with the current properties (a fresh session: avatars and statistics start empty). Returns at once; the connection is made in the background and reported by [signal connected]. Returns [code]false[/code] and emits [signal error_occurred] when the settings are invalid or the UDP port cannot be bound. Does nothing when already running.
			</description>
		</method>
		<method name="start_capture">
			<return type="int" />
			<description>
				Asks Axis Studio to start capturing ([code]StartCapture[/code]). Returns the request id.
			</description>
		</method>
		<method name="start_recording">
			<return type="int" />
			<param index="0" name="take_name" type="String" default="&quot;&quot;" />
			<description>
				Asks Axis Studio to record a take ([code]StartRecored[/code], Noitom's spelling) under [param take_name] (Axis Studio picks one when empty). Returns the request id. [signal axis_recording_changed] follows when Axis Studio reports that recording started.
			</description>
		</method>
		<method name="stop">
			<return type="void" />
			<description>
				Stops the network thread (joined within about 100 ms). The newest frames, avatars and statistics stay readable until the next [method start]. Emits [signal disconnected] with the reason [code]"stopped"[/code] if the source was connected.
			</description>
		</method>
		<method name="stop_capture">
			<return type="int" />
			<description>
				Asks Axis Studio to stop capturing ([code]StopCapture[/code], sensors hibernate). Returns the request id.
			</description>
		</method>
		<method name="stop_recording">
			<return type="int" />
			<description>
				Asks Axis Studio to stop recording the take ([code]StopRecored[/code]). Returns the request id.
			</description>
		</method>
		<method name="zero_position">
			<return type="int" />
			<param index="0" name="avatar" type="Variant" default="&quot;&quot;" />
			<description>
				Asks Axis Studio to bring the performer back to the origin ([code]ZeroPosition[/code]). [param avatar] as in [method calibrate]. Returns the request id (0 only when too many requests are waiting; a [signal command_replied] with stage [code]"send_failed"[/code] says so).
			</description>
		</method>
	</methods>
	<members>
		<member name="autostart" type="bool" setter="set_autostart" getter="get_autostart" default="true">
			Start when entering the scene tree, in the editor as well as in the running game.
		</member>
		<member name="command_host" type="String" setter="set_command_host" getter="get_command_host" default="&quot;&quot;">
			UDP only: the address of Axis Studio that remote-control commands are sent to (over TCP they go up the connection to [member host]). Empty: commands fail with stage [code]"send_failed"[/code].
		</member>
		<member name="command_port" type="int" setter="set_command_port" getter="get_command_port" default="7003">
			UDP only: the port of Axis Studio for remote-control commands (see [member command_host]).
		</member>
		<member name="command_timeout" type="float" setter="set_command_timeout" getter="get_command_timeout" default="3.0">
			A remote-control request that hears nothing for this long (since it was sent or since its last reply) reports stage [code]"no_reply"[/code]. From 0.05 s to 3600 s; values beyond are clamped.
		</member>
		<member name="emit_calc_frames" type="bool" setter="set_emit_calc_frames" getter="get_emit_calc_frames" default="false">
			Emit [signal calc_frame_received] when a new calculation frame has arrived (checked once per process frame, so at most one signal per avatar and process frame, however many frames arrived; see the signal).
		</member>
		<member name="host" type="String" setter="set_host" getter="get_host" default="&quot;127.0.0.1&quot;">
			TCP: the address of the machine running Axis Studio. UDP: the local address to bind ([code]"0.0.0.0"[/code] for every interface). Changing it while running reconnects.
		</member>
		<member name="port" type="int" setter="set_port" getter="get_port" default="7001">
			TCP: Axis Studio's BVH broadcast port. UDP: the local port to bind (0 picks a free one, see [code]bound_port[/code] in [method get_stats]). Changing it while running reconnects.
		</member>
		<member name="publish_xr_trackers" type="bool" setter="set_publish_xr_trackers" getter="get_publish_xr_trackers" default="true">
			If [code]true[/code], every avatar is also published on the [XRServer] as an [XRBodyTracker] and two [XRHandTracker]s while it is active, so that [XRBodyModifier3D], [XRHandModifier3D], [XRNode3D] and tools that take body trackers can use it. The trackers are added when the avatar appears and removed when it is lost or the receiver stops. Each stream frame updates them once, on the main thread; [member XRBodyTracker.has_tracking_data] turns [code]false[/code] when no frame came for half the [member stale_timeout]. Joints follow the Godot humanoid convention of [SkeletonProfileHumanoid]; the body tracker's [code]"default"[/code] pose is the hips on the floor, each hand tracker's is its palm. The conversion is described in [code]docs/xr_trackers.md[/code].
		</member>
		<member name="relay_channel" type="int" setter="set_relay_channel" getter="get_relay_channel" default="0">
			The [MultiplayerPeer] channel the relay sends on ([member relay_to_multiplayer]). 0 uses the peer's default channels; another channel must exist on the peer (for ENet, [code]channel_count[/code] of [method ENetMultiplayerPeer.create_server]).
		</member>
		<member name="relay_to_multiplayer" type="bool" setter="set_relay_to_multiplayer" getter="get_relay_to_multiplayer" default="false">
			If [code]true[/code], this receiver is a stage: while the tree's [SceneMultiplayer] is a server, every performer is sent to every connected peer, one pose packet per stream frame (300 bytes for 59 joints: the hips position in 0.1 mm steps and every rotation within 0.04°, docs/protocol.md §8) with [method SceneMultiplayer.send_bytes] on an unreliable-ordered channel, and the roster (names, skeleton, bone offsets, rate) reliably whenever it changes and to every peer that connects. The packets are encoded on the network thread; the main thread only sends them. Viewers set [member transport] to [constant TRANSPORT_MULTIPLAYER]. Changing it while running restarts.
		</member>
		<member name="reconnect_interval" type="float" setter="set_reconnect_interval" getter="get_reconnect_interval" default="0.5">
			Longest wait in seconds between two connection attempts; retries start faster and back off up to this. From 0.02 s to 10 s; values beyond are clamped.
		</member>
		<member name="rotation_order" type="int" setter="set_rotation_order" getter="get_rotation_order" enum="AxisMocapReceiver.RotationOrder" default="2">
			The channel order of the Euler angles in the stream, as set in Axis Studio's broadcast settings (YXZ by default). Changing it while running restarts.
		</member>
		<member name="simulate" type="bool" setter="set_simulate" getter="get_simulate" default="false">
			Stream the built-in simulator (a procedural walk, binary BVH with displacement) in-process instead of connecting. Changing it while running restarts.
		</member>
		<member name="simulator_avatars" type="int" setter="set_simulator_avatars" getter="get_simulator_avatars" default="1">
			Number of avatars the simulator sends, named [code]chr00[/code], [code]chr01[/code], ..., with the indices 0, 1, ... From 1 to 64, as many as a receiver holds at once; values beyond are clamped.
		</member>
		<member name="simulator_file" type="String" setter="set_simulator_file" getter="get_simulator_file" default="&quot;&quot;">
			A file the simulator plays instead of its built-in walk ([code]res://[/code], [code]user://[/code] or a system path). A [code].bvh[/code] file's motion rows are sent with [member simulator_packets], [member simulator_rate] and [member rotation_order]. A capture ([code].axcap[/code], written by [code]axis-mocap record[/code]) sends its own bytes with their own timing and senders, exactly as [code]axis-mocap replay[/code] and [code]serve --capture[/code] play it: cut at whole frames, a half frame left at a reconnect dropped, damaged chunks skipped. When a file that does not loop has played out, [signal disconnected] says so and what the capture lost on the way, in the CLI's words. Empty: the walk. Changing it while simulating restarts; a missing file is a configuration warning.
		</member>
		<member name="simulator_loop" type="bool" setter="set_simulator_loop" getter="get_simulator_loop" default="true">
			Start [member simulator_file] over at its end. Off, the simulator ends there like a server closing: [signal disconnected] follows with the reason.
		</member>
		<member name="simulator_packets" type="int" setter="set_simulator_packets" getter="get_simulator_packets" enum="AxisMocapReceiver.SimulatorPackets" default="0">
			What the simulator sends: binary BVH (the default), BVH string frames, calculation ("Calc") frames, or binary BVH and Calc together (one of each per avatar and frame, as Axis Studio sends with both broadcasts on one connection). With Calc only, [method get_calc_frame] and [signal calc_frame_received] have data but there is no BVH pose for modifiers. Changing it while simulating restarts.
		</member>
		<member name="simulator_prop" type="bool" setter="set_simulator_prop" getter="get_simulator_prop" default="false">
			The simulator sends generation C frames (version 2.1.0.4) with a stick in the right hand as rigid body 1 and foot grounding.
		</member>
		<member name="simulator_rate" type="int" setter="set_simulator_rate" getter="get_simulator_rate" default="60">
			Frames per second the simulator sends, from 1 to 10000 (Axis Studio sends 60, 90, 120 or 240); values beyond are clamped.
		</member>
		<member name="skeleton_kind" type="int" setter="set_skeleton_kind" getter="get_skeleton_kind" enum="AxisMocapReceiver.SkeletonKind" default="0">
			Which 59-joint skeleton the source streams: Axis Studio, or the legacy Axis Neuron one. Part of the session's configuration, like [member rotation_order]: changing it while running restarts.
		</member>
		<member name="stale_timeout" type="float" setter="set_stale_timeout" getter="get_stale_timeout" default="1.0">
			Seconds without a frame after which an avatar is reported lost ([signal avatar_lost]). From 0.05 s to 3600 s; values beyond are clamped.
		</member>
		<member name="xr_tracker_prefix" type="String" setter="set_xr_tracker_prefix" getter="get_xr_tracker_prefix" default="&quot;/axis&quot;">
			Start of the XR tracker names: the body tracker of avatar [code]chr00[/code] is [code]&lt;prefix&gt;/chr00[/code], its hands [code]&lt;prefix&gt;/chr00/left_hand[/code] and [code]&lt;prefix&gt;/chr00/right_hand[/code] (an avatar without a name is [code]avatar&lt;index&gt;[/code]). When another tracker already has the name, for example the same performer through a second receiver, [code]_2[/code], [code]_3[/code], ... is appended, so names never collide; give each receiver its own prefix to make the names predictable. [method get_xr_tracker_name] returns the name in use.
		</member>
		<member name="transport" type="int" setter="set_transport" getter="get_transport" enum="AxisMocapReceiver.Transport" default="0">
			Connect to Axis Studio over TCP, receive its UDP datagrams, or take a stage's performers over the tree's multiplayer peer ([constant TRANSPORT_MULTIPLAYER]). Changing it while running reconnects.
		</member>
	</members>
	<signals>
		<signal name="avatar_added">
			<param index="0" name="index" type="int" />
			<param index="1" name="name" type="String" />
			<description>
				The first frame of an avatar arrived (or the first one after it was lost).
			</description>
		</signal>
		<signal name="avatar_lost">
			<param index="0" name="index" type="int" />
			<param index="1" name="name" type="String" />
			<description>
				No frame of the avatar arrived for [member stale_timeout] seconds.
			</description>
		</signal>
		<signal name="axis_recording_changed">
			<param index="0" name="recording" type="bool" />
			<param index="1" name="take_name" type="String" />
			<param index="2" name="path" type="String" />
			<description>
				Axis Studio reported that recording a take started ([param recording] true) or stopped. [param path] is Axis Studio's take folder, name and suffix as it reports them (a path on the machine running Axis Studio).
			</description>
		</signal>
		<signal name="calc_frame_received">
			<param index="0" name="index" type="int" />
			<description>
				A new calculation frame of the avatar is available from [method get_calc_frame]. Only with [member emit_calc_frames]. Checked once per process frame, for the newest frame only: when the stream is faster than the game loop (a 60 Hz stream at 30 fps), the frames in between get no signal and [method get_calc_frame] never returns them. To see every frame (a logger, a CSV), use a Calc tap: [method open_calc_tap] and [method AxisMocapCalcTap.take_frames].
			</description>
		</signal>
		<signal name="calibration_progress">
			<param index="0" name="id" type="int" />
			<param index="1" name="poses" type="PackedStringArray" />
			<param index="2" name="pose" type="String" />
			<param index="3" name="step" type="String" />
			<param index="4" name="value" type="int" />
			<description>
				Progress of the calibration request [param id]: [param step] is [code]"PreparePoses"[/code] (the list of [param poses] was announced), [code]"PreparePose"[/code] ([param value] is the countdown before [param pose]) or [code]"PoseCollect"[/code] ([param value] is 0 to 100 while [param pose] is collected). Pose names are Axis Studio's and not documented.
			</description>
		</signal>
		<signal name="command_replied">
			<param index="0" name="id" type="int" />
			<param index="1" name="command" type="String" />
			<param index="2" name="stage" type="String" />
			<param index="3" name="code" type="int" />
			<param index="4" name="message" type="String" />
			<description>
				A reply to the request [param id] ([param command] is the wire name, e.g. [code]"ZeroPosition"[/code]). [param stage] is [code]"response"[/code] (accepted), [code]"progress"[/code] (calibration, see [signal calibration_progress]), or a final one: [code]"result"[/code] ([param code] as Axis Studio sent it; 0 is taken as success, which is an inference), [code]"no_reply"[/code] (timed out, see [member command_timeout]) or [code]"send_failed"[/code] (not connected, or the request could not be sent; [param message] says why). [param code] is -1 when not given.
			</description>
		</signal>
		<signal name="connected">
			<description>
				TCP connected, UDP port bound, or simulator started.
			</description>
		</signal>
		<signal name="disconnected">
			<param index="0" name="reason" type="String" />
			<description>
				The source went away (a TCP reconnect follows while running), or [method stop] was called ([code]reason[/code] is then [code]"stopped"[/code]).
			</description>
		</signal>
		<signal name="error_occurred">
			<param index="0" name="message" type="String" />
			<description>
				A problem worth showing: a failed connection attempt, undecodable data, a queue overflow, or invalid settings.
			</description>
		</signal>
	</signals>
	<constants>
		<constant name="TRANSPORT_TCP" value="0" enum="Transport">
			Connect to Axis Studio's TCP server.
		</constant>
		<constant name="TRANSPORT_UDP" value="1" enum="Transport">
			Bind a UDP port and take the datagrams Axis Studio sends to it.
		</constant>
		<constant name="TRANSPORT_MULTIPLAYER" value="2" enum="Transport">
			A viewer of a stage's relay ([member relay_to_multiplayer]): the packets [signal SceneMultiplayer.peer_packet] delivers from the multiplayer server (peer 1), and only those, become frames that take the same route as a socket's, so modifiers, recorders, XR trackers and [method get_stats] work unchanged (the props and foot grounding of generation C frames are not relayed yet). Set the tree's [member MultiplayerAPI.multiplayer_peer] to a client ([ENetMultiplayerPeer], [WebSocketMultiplayerPeer], ...) and leave [member simulate] off; [member skeleton_kind] follows the stage's roster; [member host] and [member port] are not used. The node must be in the tree when it starts. [member rotation_order] may differ from the stage's.
		</constant>
		<constant name="ROTATION_ORDER_XYZ" value="0" enum="RotationOrder">
			Channels X, Y, Z.
		</constant>
		<constant name="ROTATION_ORDER_XZY" value="1" enum="RotationOrder">
			Channels X, Z, Y.
		</constant>
		<constant name="ROTATION_ORDER_YXZ" value="2" enum="RotationOrder">
			Channels Y, X, Z (Axis Studio's default).
		</constant>
		<constant name="ROTATION_ORDER_YZX" value="3" enum="RotationOrder">
			Channels Y, Z, X.
		</constant>
		<constant name="ROTATION_ORDER_ZXY" value="4" enum="RotationOrder">
			Channels Z, X, Y.
		</constant>
		<constant name="ROTATION_ORDER_ZYX" value="5" enum="RotationOrder">
			Channels Z, Y, X.
		</constant>
		<constant name="SKELETON_AXIS_STUDIO" value="0" enum="SkeletonKind">
			Axis Studio's skeleton: Neck, Neck1, Head; shoulders under Spine2.
		</constant>
		<constant name="SKELETON_AXIS_NEURON" value="1" enum="SkeletonKind">
			The legacy Axis Neuron skeleton: Spine3, Neck, Head; shoulders under Spine3.
		</constant>
		<constant name="SIMULATOR_PACKETS_BVH" value="0" enum="SimulatorPackets">
			Binary BVH frames with displacement, as Axis Studio sends them.
		</constant>
		<constant name="SIMULATOR_PACKETS_BVH_STRING" value="1" enum="SimulatorPackets">
			BVH string frames ([code]"&lt;index&gt; &lt;name&gt; v0 ... vN ||"[/code]).
		</constant>
		<constant name="SIMULATOR_PACKETS_CALC" value="2" enum="SimulatorPackets">
			Axis Studio calculation frames (sensor and bone quaternions, gyro, acceleration, velocity, position per body part).
		</constant>
		<constant name="SIMULATOR_PACKETS_BVH_AND_CALC" value="3" enum="SimulatorPackets">
			Binary BVH frames and Calc frames of the same instant: modifiers get a pose and the Calc plot gets data from one receiver.
		</constant>
		<constant name="XR_TRACKER_BODY" value="0" enum="XrTracker">
			The avatar's [XRBodyTracker].
		</constant>
		<constant name="XR_TRACKER_LEFT_HAND" value="1" enum="XrTracker">
			The avatar's left [XRHandTracker].
		</constant>
		<constant name="XR_TRACKER_RIGHT_HAND" value="2" enum="XrTracker">
			The avatar's right [XRHandTracker].
		</constant>
	</constants>
</class>
