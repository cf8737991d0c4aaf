<?xml version="1.0" encoding="UTF-8" ?>
<class name="AxisMocapCalcCsv" inherits="RefCounted" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://raw.githubusercontent.com/godotengine/godot/master/doc/class.xsd">
	<brief_description>
		Keeps recent calculation ("Calc") frames of one avatar and writes them as CSV, with the columns of [code]axis-mocap csv[/code].
	</brief_description>
	<description>
		Feed it every frame of a lossless Calc tap with [method capture_calc_tap], or frames of your own (such as [method AxisMocapReceiver.get_calc_frame]'s newest frame, which misses frames when the script runs slower than the stream) with [method capture]; it keeps the last [member max_frames] of them. [method write] writes them with the C++ CSV writer of the command-line tool, so the file has the same header and the same numbers as [code]axis-mocap csv[/code] for those frames: [code]Timestamp, Avatar-Index, Avatar-Name, Frame-Index[/code], then per body part the fields of the frame's [code]mask[/code] in Axis Studio's CSV order, named [code]&lt;Bone&gt;-&lt;Field&gt;-&lt;axis&gt;[/code]: [code]Sensor-Lost[/code], [code]Sensor-Quat-x/y/z/w[/code], [code]Sensor-Gyro[/code], [code]Sensor-Acce[/code], [code]Joint-Velo[/code], [code]Joint-Posi[/code], [code]Bone-Quat[/code]. The "Axis Mocap" editor panel uses it for its Export CSV button.
		[codeblock]
		var csv := AxisMocapCalcCsv.new()
		var tap := receiver.open_calc_tap(0)
		func _process(_delta):
		    csv.capture_calc_tap(tap)  # every Calc frame since the last call
		func save():
		    csv.write("user://calc.csv", receiver.skeleton_kind, 0, "chr00")
		[/codeblock]
	</description>
	<tutorials>
	</tutorials>
	<methods>
		<method name="capture">
			<return type="bool" />
			<param index="0" name="frame" type="Dictionary" />
			<param index="1" name="time" type="float" />
			<description>
				Keeps [param frame] (a [Dictionary] like [method AxisMocapReceiver.get_calc_frame]'s), stamped [param time] seconds, unless it is empty or has the same [code]frame_index[/code] as the frame kept last (without [code]frame_index[/code], the same [code]position[/code] array). The body part count is the length of the longest field array; a missing or shorter array leaves its field at the default (identity quaternion, zero vector, not lost). A frame without [code]mask[/code] (from a legacy Axis Neuron stream) counts as mask [code]0xFE[/code]. When more than [member max_frames] are kept, the oldest is dropped. Returns [code]true[/code] when the frame was kept.
			</description>
		</method>
		<method name="capture_calc_tap">
			<return type="int" />
			<param index="0" name="tap" type="AxisMocapCalcTap" />
			<description>
				Keeps every frame of the Calc tap [param tap] ([method AxisMocapReceiver.open_calc_tap]) not taken before, in order, stamped with its receive time (so the file's [code]Timestamp[/code] is seconds since the first kept frame's arrival, as with a live [code]axis-mocap csv[/code]), and returns how many. Unlike [method capture] it never skips a frame; frames the tap itself lost are counted by [method AxisMocapCalcTap.get_overflows]. Takes nothing from a closed tap. A legacy Axis Neuron frame is kept as [method capture] keeps one. When more than [member max_frames] are kept, the oldest are dropped.
			</description>
		</method>
		<method name="clear">
			<return type="void" />
			<description>
				Drops every kept frame, and forgets the last frame index, so the next frame is kept whatever its index.
			</description>
		</method>
		<method name="get_frame_count" qualifiers="const">
			<return type="int" />
			<description>
				How many frames are kept.
			</description>
		</method>
		<method name="write" qualifiers="const">
			<return type="int" enum="Error" />
			<param index="0" name="path" type="String" />
			<param index="1" name="skeleton" type="int" enum="AxisMocapReceiver.SkeletonKind" default="0" />
			<param index="2" name="avatar_index" type="int" default="0" />
			<param index="3" name="avatar_name" type="String" default="&quot;&quot;" />
			<description>
				Writes the kept frames to [param path] ([code]res://[/code], [code]user://[/code] or a file system path), one row per frame, timestamps in seconds from the first kept frame. Columns are named after the bones of [param skeleton]; the avatar columns hold [param avatar_index] and [param avatar_name] (quoted when it holds a comma, quote or line break; a leading [code]= + - @[/code] gets an apostrophe so that spreadsheets do not run it). As in [code]axis-mocap csv[/code], the first frame decides the columns and frames with another mask or body part count are left out. With no frames kept the file is empty. Returns [constant OK], [constant ERR_FILE_CANT_OPEN] or [constant ERR_FILE_CANT_WRITE].
			</description>
		</method>
	</methods>
	<members>
		<member name="max_frames" type="int" setter="set_max_frames" getter="get_max_frames" default="7200">
			How many frames are kept at most (the default is two minutes at 60 Hz); at least 1. Lowering it drops the oldest frames at once.
		</member>
	</members>
</class>
