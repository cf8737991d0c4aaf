<?xml version="1.0" encoding="UTF-8" ?>
<class name="AxisMocapCalcTap" inherits="RefCounted" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://raw.githubusercontent.com/godotengine/godot/master/doc/class.xsd">
	<brief_description>
		A lossless Calc tap of an [AxisMocapReceiver]: every calculation ("Calc") frame of one avatar, kept until the script takes it. Closes itself when freed.
	</brief_description>
	<description>
		Made by [method AxisMocapReceiver.open_calc_tap]. From then on, every Calc frame of its avatar the receiver takes in (Axis Studio's and legacy Axis Neuron's, in arrival order) waits in the tap until [method take_frames] or [method AxisMocapCalcCsv.capture_calc_tap] takes it, however slowly the script runs: unlike [method AxisMocapReceiver.get_calc_frame] and [signal AxisMocapReceiver.calc_frame_received], which only see the newest frame. The tap holds up to the [code]capacity[/code] given to [method AxisMocapReceiver.open_calc_tap] between two takes; beyond, the oldest frames are lost and counted in [method get_overflows]. Several taps may share an avatar; each gets every frame.
		The tap is closed when the last reference to the handle is dropped (or by [method close]), so a tap nobody holds costs nothing: the receiver no longer copies frames for it ([code]calc_taps[/code] and [code]calc_tap_frames[/code] of [method AxisMocapReceiver.get_stats] show it). The tap stays open across the receiver's [method AxisMocapReceiver.stop] and [method AxisMocapReceiver.start], and across a setting that restarts it: the frames of a stopped session wait until the next start, which drops them. When the receiver is freed, the handle is closed: it reads nothing and [method is_open] is [code]false[/code]. A handle made with [code]new()[/code] is closed.
		[codeblock]
		var tap: AxisMocapCalcTap
		var log := FileAccess.open("user://accel.txt", FileAccess.WRITE)
		func _ready():
		    tap = receiver.open_calc_tap(0)
		func _process(_delta):
		    for frame in tap.take_frames():  # every frame since the last call
		        log.store_line("%d %s" % [frame.frame_index, frame.accel[0]])
		    if tap.get_overflows() > 0:
		        push_warning("frames were lost")
		[/codeblock]
	</description>
	<tutorials>
	</tutorials>
	<methods>
		<method name="close">
			<return type="void" />
			<description>
				Closes the tap now, before the handle is freed: its pending frames are dropped and the receiver copies no more frames for it. Closing a closed tap does nothing.
			</description>
		</method>
		<method name="get_avatar" qualifiers="const">
			<return type="int" />
			<description>
				The avatar index the tap was opened on (-1 for a handle made with [code]new()[/code]).
			</description>
		</method>
		<method name="get_overflows" qualifiers="const">
			<return type="int" />
			<description>
				Frames the tap lost since it opened because its ring was full: [method take_frames] (or [method AxisMocapCalcCsv.capture_calc_tap]) was not called for longer than the ring's [code]capacity[/code] frames last. The oldest frames are the ones lost, so they show as a gap in [code]frame_index[/code]. Each loss is also reported by [signal AxisMocapReceiver.error_occurred] and a warning. 0 when the tap is closed.
			</description>
		</method>
		<method name="get_pending" qualifiers="const">
			<return type="int" />
			<description>
				Frames waiting in the tap for the next [method take_frames]. 0 when the tap is closed.
			</description>
		</method>
		<method name="is_open" qualifiers="const">
			<return type="bool" />
			<description>
				[code]true[/code] until [method close] is called or the receiver is freed.
			</description>
		</method>
		<method name="take_frames">
			<return type="Dictionary[]" />
			<description>
				Every frame of the tap not taken before, oldest first, and empties the tap. Each is a [Dictionary] with the keys of [method AxisMocapReceiver.get_calc_frame], plus [code]avatar[/code] (int), [code]sequence[/code] (int, the receiver's per-avatar count of frames taken in, increasing within a session) and [code]time[/code] (float, seconds on the monotonic clock when the frame was received; differences are what matters). Empty when nothing arrived since the last call or the tap is closed.
			</description>
		</method>
	</methods>
</class>
