<?xml version="1.0" encoding="UTF-8" ?>
<class name="AxisMocapModifier3D" inherits="SkeletonModifier3D" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://raw.githubusercontent.com/godotengine/godot/master/doc/class.xsd">
	<brief_description>
		Drives its parent Skeleton3D with live motion capture from an AxisMocapReceiver.
	</brief_description>
	<description>
		Add it as a child of the [Skeleton3D] to drive, point [member receiver] at an [AxisMocapReceiver] and give it a [MocapSkeleton] with the bone map. In every modification pass of the skeleton it takes the newest frame of the chosen avatar, retargets it onto the rig and sets the poses of the bones the mapping drives (their rotations, and the positions of the Hips and, with root motion, the root bone).
		It touches only those bones: unmapped bones (face, eyes, tail, props, twist bones) and bones switched off by [member MocapSkeleton.enable_body], [member MocapSkeleton.enable_left_hand] or [member MocapSkeleton.enable_right_hand] keep whatever an [AnimationPlayer] or an earlier modifier set, and the driven bones below them still get the performer's world rotation. Turn on [member reset_undriven_bones] to put them in the reference pose instead.
		The motion is applied in the character's own frame, not in the raw skeleton space: see [member detected_rig_frame] and [member MocapSkeleton.rig_frame]. A Blender armature (rotated 90 degrees about X, scaled 0.01), a rig facing -Z or +-X, and a model placed and turned anywhere all follow the performer relative to the character's own facing.
		As for every [SkeletonModifier3D], it runs after animation playback, [member SkeletonModifier3D.influence] blends its result with the pose underneath and [member SkeletonModifier3D.active] switches it off. It works in the editor (the model follows the performer in the viewport without running the scene) and in exported games.
		Until a frame has arrived the skeleton keeps its pose. Changing the rig's bones or rests, the mapping or the receiver's skeleton settings is picked up on the next pass.
	</description>
	<tutorials>
	</tutorials>
	<methods>
		<method name="get_configuration_warnings" qualifiers="const">
			<return type="PackedStringArray" />
			<description>
				The configuration warnings the Scene dock shows for this node (no receiver, a path that is not an [AxisMocapReceiver], no [member mocap_skeleton], or a mapping that [method MocapSkeleton.validate] rejects; the missing [Skeleton3D] parent is [SkeletonModifier3D]'s own warning); empty when the setup is complete. They are re-checked whenever one of their causes changes.
			</description>
		</method>
		<method name="calibrate">
			<return type="bool" />
			<description>
				Calls [method MocapSkeleton.calibrate] with this modifier's receiver, avatar and skeleton: the performer's current pose and the rig's current pose become the reference pair. Returns [code]false[/code] when something is missing or no frame has arrived.
			</description>
		</method>
		<method name="get_process_time_usec" qualifiers="const">
			<return type="float" />
			<description>
				This modifier's own main-thread time per skeleton update, in microseconds, averaged over the last 64 updates: reading the shared pose, retargeting (unless the receiver's thread did it, see [member retarget_on_receive_thread]) and setting the driven bones. The engine's own update of the skeleton's bones comes on top. Use it to see what driving a rig costs.
			</description>
		</method>
		<method name="has_pose" qualifiers="const">
			<return type="bool" />
			<description>
				Whether the last modification pass applied a mocap pose (there was a receiver, a mapping and a frame).
			</description>
		</method>
		<method name="is_retargeted_on_receive_thread" qualifiers="const">
			<return type="bool" />
			<description>
				Whether the last modification pass applied a pose that the [AxisMocapReceiver]'s thread had retargeted (see [member retarget_on_receive_thread]); [code]false[/code] when the main thread retargeted it, or when no pose was applied.
			</description>
		</method>
	</methods>
	<members>
		<member name="avatar_index" type="int" setter="set_avatar_index" getter="get_avatar_index" default="0">
			The avatar to follow, by its index in the stream (Axis Studio numbers its performers 0, 1, 2 ...). The inspector lists 0 to 63, as many avatars as a receiver holds at once; a script may set a greater index, and a negative one is clamped to 0. Ignored while [member avatar_name] is set.
		</member>
		<member name="avatar_name" type="String" setter="set_avatar_name" getter="get_avatar_name" default="&quot;&quot;">
			When not empty, follow the avatar with this name instead of [member avatar_index].
		</member>
		<member name="detected_reference" type="String" setter="" getter="get_detected_reference" default="&quot;&quot;">
			Read-only: the rig's reference pose the retargeter uses and why, for example [code]automatic T-pose (rest is an A-pose, arms 56° down)[/code], [code]rest (rest is a T-pose, arms 0° off)[/code] or [code]calibrated[/code]. Chosen by [member MocapSkeleton.reference_pose]. Empty until the first pass with a receiver and a mapping.
		</member>
		<member name="detected_rig_frame" type="String" setter="" getter="get_detected_rig_frame" default="&quot;&quot;">
			Read-only: the character's frame the retargeter uses, in the skeleton's own space and in words, for example [code]up +Z, forward -Y (armature rotated, scale 0.01)[/code] for a Blender export, or [code]up +Y, forward -Z (faces -Z in the model)[/code]. It is worked out from the rest pose (up from Hips to Head, left from the right thigh to the left thigh) and squared to the axes of the model root (the skeleton's owner, i.e. the imported scene's root) through the node transforms between them. Empty until the first pass with a receiver and a mapping. If it is wrong, set [member MocapSkeleton.rig_frame] and [member MocapSkeleton.facing_yaw].
		</member>
		<member name="mocap_skeleton" type="MocapSkeleton" setter="set_mocap_skeleton" getter="get_mocap_skeleton">
			The bone map, retarget options and calibration for this rig.
		</member>
		<member name="receiver" type="NodePath" setter="set_receiver" getter="get_receiver" default="NodePath(&quot;&quot;)">
			Path (relative to this node) of the [AxisMocapReceiver] to read frames from.
		</member>
		<member name="reset_undriven_bones" type="bool" setter="set_reset_undriven_bones" getter="get_reset_undriven_bones" default="false">
			When on, bones the mapping does not drive (unmapped, or switched off by the [MocapSkeleton]'s [code]enable_*[/code] options) are set to the reference pose (the calibration's, else the rest) in every pass. When off (the default) they are not touched, so animations and other modifiers keep control of them.
		</member>
		<member name="retarget_on_receive_thread" type="bool" setter="set_retarget_on_receive_thread" getter="get_retarget_on_receive_thread" default="true">
			Retarget each stream frame on the [AxisMocapReceiver]'s own thread, right after it decodes the frame, so that the main thread only sets the bones (see [method get_process_time_usec]). It applies when the pose shown is the newest frame as it is ([member MocapSkeleton.interpolation_delay] is 0; [member MocapSkeleton.filter_enabled] then filters every stream frame on that thread) and the parts of the rig the retarget reads (the bones above the Hips, with [member reset_undriven_bones] off) have held still for a few passes; otherwise, and for a rig whose root an animation moves, the main thread retargets as before. The pose applied is the same either way. Turn it off to keep all the work on the main thread.
		</member>
	</members>
	<signals>
		<signal name="pose_applied">
			<description>
				Emitted in each modification pass after the mocap pose was written to the skeleton, before the skeleton blends it by influence. The skeleton's bone poses read in a handler are the retargeted ones.
			</description>
		</signal>
	</signals>
</class>
