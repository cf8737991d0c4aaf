<?xml version="1.0" encoding="UTF-8" ?>
<class name="AxisMocapRecorder" inherits="Node" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://raw.githubusercontent.com/godotengine/godot/master/doc/class.xsd">
	<brief_description>
		Records the output of an AxisMocapModifier3D into an Animation and an AnimationLibrary file.
	</brief_description>
	<description>
		Between [method start] and [method stop] it records every stream frame of the [member modifier]'s avatar, whatever the render rate: frames come from the [AxisMocapReceiver]'s lossless queue, not from render frames, and each is retargeted onto the rig with the modifier's mapping and settings (unfiltered). Keys sit at stream time (the frames' receive times, fitted over the stream's frame counter so that frames read in bursts stay evenly spaced), so a 120 Hz stream gives 120 keys per second before key reduction even with the main loop at 30 fps. Frames are taken in frame_index order, not by arrival time (the frames of one network read share it): a repeated frame_index is skipped, and a frame_index that goes back (a new session, e.g. Axis Studio restarted) or jumps more than 1025 ahead continues the take one frame later. Frames missing from the stream (a gap in the BVH frame_index) stay missing: the pose before the gap holds until the first frame after it, nothing is interpolated across it ([method get_dropped_frames] counts them). Then it builds an [Animation] with a rotation-3D track for every bone and position-3D tracks for the bones whose position moves (the Hips, and the root with root motion). Keys are reduced within [member rotation_tolerance_deg] and [member position_tolerance_m] of the recorded curve. Track paths are relative to the root node of [member animation_player], so the clip plays back on that player.
		The animation carries metadata: [code]axis_first_frame_index[/code] (BVH frame_index of the first frame), [code]axis_dropped_frames[/code], and, when Axis Studio sends timecode, [code]axis_timecode[/code] (a [Dictionary] like [method AxisMocapReceiver.get_timecode]) of the first frame.
		[method stop] returns at once, whatever the take's length: keys are reduced as frames arrive (the take holds its reduced keys and a small window, not every frame), and a worker thread builds the [Animation] and writes the file. When the Animation is built, it is added to the player's library on the main thread and [signal recording_stopped] hands it over; then [signal take_saved] or [signal take_save_failed] says how the file went. A new take may start while the last one is being finalised ([method get_finalizing_takes], [method get_finalize_progress]). A main thread that stalls for less than 5 seconds loses no frame: the receiver keeps the frames a recorder needs for that long.
		The take is added to the library [member library_name] of the player (created when missing) and saved to [member library_path]: [code].res[/code] (binary, compressed) by default, or [code].tres[/code]. The file is written next to the target as [code].&lt;name&gt;.saving.&lt;ext&gt;[/code] and then renamed over it, so a failed save never destroys an existing library. Existing takes are never replaced: a name already used gets a [code]_2[/code], [code]_3[/code], ... suffix.
		It works in the editor as in a running game; in the editor the file system dock is told about the saved file.
	</description>
	<tutorials>
	</tutorials>
	<methods>
		<method name="get_configuration_warnings" qualifiers="const">
			<return type="PackedStringArray" />
			<description>
				The configuration warnings the Scene dock shows for this node (no [member modifier] or [member animation_player], or paths that point at nodes of another type); empty when the setup is complete. They are re-checked whenever one of their causes changes.
			</description>
		</method>
		<method name="free_take_name" qualifiers="static">
			<return type="String" />
			<param index="0" name="library" type="AnimationLibrary" />
			<param index="1" name="name" type="String" />
			<description>
				The name a take gets in [param library]: [param name] when it is free, else [param name] followed by [code]_2[/code], [code]_3[/code]...; an empty [param name] gives the first free [code]take_001[/code], [code]take_002[/code]... [method stop] names takes this way, and the editor's panel uses it to propose a name. [param library] may be [code]null[/code] (every name is free).
			</description>
		</method>
		<method name="get_dropped_frames" qualifiers="const">
			<return type="int" />
			<description>
				Stream frames missing from the current (or just stopped) take: the sum of its frame_index gaps.
			</description>
		</method>
		<method name="get_finalize_progress" qualifiers="const">
			<return type="float" />
			<description>
				How far the oldest take being finalised is, from 0 to 1 (building its [Animation], then writing the file); 1 when none is.
			</description>
		</method>
		<method name="get_finalizing_takes" qualifiers="const">
			<return type="PackedStringArray" />
			<description>
				Names of the takes stopped but not yet saved, oldest first (empty when every take is written). The editor's panel shows their progress.
			</description>
		</method>
		<method name="get_last_bvh_path" qualifiers="const">
			<return type="String" />
			<description>
				Path of the BVH file written for the last take (see [member export_bvh]), or empty.
			</description>
		</method>
		<method name="get_recorded_frames" qualifiers="const">
			<return type="int" />
			<description>
				Number of stream frames recorded in the current (or just stopped) take, before key reduction.
			</description>
		</method>
		<method name="get_recorded_length" qualifiers="const">
			<return type="float" />
			<description>
				Time in seconds of the newest recorded frame since the first one (by receive time while recording; after [method stop], the key time it got in the [Animation]: keys sit on the stream's clock, the receive times fitted over the frame counter, so frames that arrive in bursts are still evenly spaced).
			</description>
		</method>
		<method name="get_take_memory" qualifiers="const">
			<return type="int" />
			<description>
				Bytes the current take holds: its reduced keys, the reduction windows, and every frame only when a BVH export needs them. It follows the keys that will be saved, not the take's length.
			</description>
		</method>
		<method name="is_recording" qualifiers="const">
			<return type="bool" />
			<description>
				Whether a take is being recorded.
			</description>
		</method>
		<method name="start">
			<return type="bool" />
			<param index="0" name="take_name" type="String" default="&quot;&quot;" />
			<description>
				Starts a take called [param take_name] (or [member take_name] when empty). Returns [code]false[/code] when already recording or when [member modifier] does not point to an [AxisMocapModifier3D] under a [Skeleton3D].
			</description>
		</method>
		<method name="stop">
			<return type="bool" />
			<description>
				Ends the take at once and hands it to a worker thread; returns [code]false[/code] when nothing is being recorded. [signal recording_stopped] follows with the [Animation] (added to the player's library), then [signal take_saved] or [signal take_save_failed] for the library file. [method get_recorded_frames], [method get_dropped_frames] and [method get_recorded_length] describe the take right after [method stop]. Leaving the scene tree while recording stops the same way; a recorder that is freed first finishes the takes still on their way.
			</description>
		</method>
		<method name="wait_for_saves">
			<return type="void" />
			<description>
				Blocks until every stopped take is built, added to the library and written, emitting the signals on the way. For teardown and for scripts that need the file now; otherwise let the signals come.
			</description>
		</method>
	</methods>
	<members>
		<member name="animation_player" type="NodePath" setter="set_animation_player" getter="get_animation_player" default="NodePath(&quot;&quot;)">
			The [AnimationPlayer] that gets the take; track paths are relative to its [member AnimationMixer.root_node]. Without one, paths are relative to the skeleton's scene owner and only the file is written.
		</member>
		<member name="bvh_on_rig" type="bool" setter="set_bvh_on_rig" getter="get_bvh_on_rig" default="false">
			With [member export_bvh]: write the BVH on the rig's skeleton (its bones, rest positions as offsets, local pose rotations in YXZ order, every stream frame of the take) instead of on the performer's Axis skeleton. The rig must have a single root bone.
		</member>
		<member name="export_bvh" type="bool" setter="set_export_bvh" getter="get_export_bvh" default="false">
			Also write each take as [code]&lt;take&gt;.bvh[/code] next to [member library_path] (or in [code]user://[/code] when that is empty): the performer's motion on the Axis skeleton the stream used (kind and rotation order of the receiver), 6 channels per joint in centimetres and degrees, or the rig's motion with [member bvh_on_rig]. [signal take_saved] is emitted with its path. The file is written by the exporter of [code]axis-mocap bvh[/code], by the same rules: one BVH frame per recorded stream frame in frame_index order; a gap of up to 1024 missing frames repeats the pose before it (so the file keeps the stream's timing); a break (a frame_index that goes back, or a longer jump) starts a new segment in the same file; a non-finite value repeats the channel's last finite one. Breaks and held values are reported with a warning. The frame time is the stream's period fitted to the receive times.
		</member>
		<member name="library_name" type="String" setter="set_library_name" getter="get_library_name" default="&quot;mocap&quot;">
			Name of the [AnimationLibrary] in the player; the take plays as [code]"&lt;library_name&gt;/&lt;take&gt;"[/code].
		</member>
		<member name="library_path" type="String" setter="set_library_path" getter="get_library_path" default="&quot;res://mocap_takes.res&quot;">
			Where the library is saved. An existing library there is loaded and extended; a file there that is not an [AnimationLibrary] is never overwritten. Empty: do not save.
		</member>
		<member name="modifier" type="NodePath" setter="set_modifier" getter="get_modifier" default="NodePath(&quot;&quot;)">
			The [AxisMocapModifier3D] whose output is recorded.
		</member>
		<member name="position_tolerance_m" type="float" setter="set_position_tolerance_m" getter="get_position_tolerance_m" default="0.0005">
			Key reduction bound for position tracks, in metres: dropped keys are never further than this from the recorded curve. 0 keeps every key.
		</member>
		<member name="rotation_tolerance_deg" type="float" setter="set_rotation_tolerance_deg" getter="get_rotation_tolerance_deg" default="0.1">
			Key reduction bound for rotation tracks, in degrees. 0 keeps every key.
		</member>
		<member name="take_name" type="String" setter="set_take_name" getter="get_take_name" default="&quot;take&quot;">
			Default name of a take when [method start] is given none.
		</member>
	</members>
	<signals>
		<signal name="recording_started">
			<param index="0" name="take_name" type="String" />
			<description>
				A take started.
			</description>
		</signal>
		<signal name="recording_stopped">
			<param index="0" name="take_name" type="String" />
			<param index="1" name="animation" type="Animation" />
			<description>
				A stopped take's [Animation] is built and in the player's library; [param take_name] is the name it got there (possibly with a suffix). Emitted after [method stop] returned, once the worker has built the animation; the library file follows ([signal take_saved]).
			</description>
		</signal>
		<signal name="take_saved">
			<param index="0" name="path" type="String" />
			<description>
				The library holding the take, or its BVH file, was saved to [param path].
			</description>
		</signal>
		<signal name="take_save_failed">
			<param index="0" name="path" type="String" />
			<param index="1" name="reason" type="String" />
			<description>
				The library file at [param path] could not be written ([param reason] says why); an existing file there is unchanged. The take is still in the player's library and was handed over by [signal recording_stopped].
			</description>
		</signal>
	</signals>
</class>
