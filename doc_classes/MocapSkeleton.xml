<?xml version="1.0" encoding="UTF-8" ?>
<class name="MocapSkeleton" inherits="Resource" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://raw.githubusercontent.com/godotengine/godot/master/doc/class.xsd">
	<brief_description>
		How Axis motion drives one rig: the bone map, retarget options and calibration.
	</brief_description>
	<description>
		A reusable resource (save it as [code].tres[/code]) that [AxisMocapModifier3D] uses to retarget the performer onto a [Skeleton3D]. Retargeting moves world-space rotation deltas from the Axis skeleton onto the rig, so rigs with any rest orientation work (Godot's humanoid profile, Mixamo, Blender, VRM rigs); the rig's rest pose is taken as the T-pose unless [method calibrate] has recorded another reference.
		[method auto_map] fills [member bone_map] from the rig's bone names; [method validate] lists what is wrong with a mapping in words suitable for the inspector.
	</description>
	<tutorials>
	</tutorials>
	<methods>
		<method name="auto_map">
			<return type="Dictionary" />
			<param index="0" name="skeleton" type="Skeleton3D" />
			<param index="1" name="preset" type="int" default="0" />
			<description>
				Replaces [member bone_map] with a mapping found for [param skeleton], in this order of trust: the humanoid table the file carries (the VRM 0.x or 1.0 [code]humanBones[/code], or the [BoneMap] set in the import dock, which the addon's importers keep on the [Skeleton3D] as the [code]axis_mocap_humanoid[/code] metadata); exact Axis names; what the names say (Godot's SkeletonProfileHumanoid, Mixamo, Unity/VRM humanoid, Blender and UE conventions); and the structure: the spine is whatever lies between the hips and the neck, spread over the Axis spine bones by order; fingers are chains counted from the hand whatever their numbering (0-2, 1-3, 2-4), with or without metacarpals, and a leaf ([code]_end[/code], [code]Tip[/code], [code]Nub[/code], or a childless bone past the Axis finger's length) is a tip, never a phalanx; a limb whose name gives no side takes it from its place on the body. No target bone is used twice. [param preset] is an index into [method get_preset_names] (0, auto-detect, is the only one so far).
				Returns [code]mapped[/code] (int), [code]unmapped_axis[/code] and [code]unmapped_target[/code] ([PackedStringArray]), [code]scores[/code] (Axis bone name to confidence: 1 exact name or the file's table, 0.9 known synonym, 0.8 by structure, 0 unmapped), [code]decisions[/code] (one [Dictionary] per Axis bone: [code]axis[/code], [code]target[/code], [code]how[/code] - [code]"humanoid table"[/code], [code]"name"[/code], [code]"structure"[/code] or [code]"left out"[/code] - and [code]why[/code] in words), [code]target_notes[/code] (rig bones deliberately left out, such as finger tips, with [code]target[/code] and [code]why[/code]), [code]table[/code] (the table used, e.g. [code]"VRM 0.x humanBones"[/code], or empty) and the counts [code]from_table[/code], [code]by_name[/code] and [code]by_structure[/code].
			</description>
		</method>
		<method name="calibrate">
			<return type="bool" />
			<param index="0" name="receiver" type="AxisMocapReceiver" />
			<param index="1" name="avatar" type="int" />
			<param index="2" name="skeleton" type="Skeleton3D" />
			<description>
				Makes the performer's current pose (the newest frame of [param avatar]) and the rig's current bone poses the reference pair: from now on that performer pose shows that rig pose. A rig left at its rest keeps its default reference (see [member reference_pose]: the automatic T-pose of an A-pose rig), so calibrating works on top of it; a rig posed by hand makes that pose the reference. Use it to remove a performer's offsets. Stores the result in [member calibration]. Returns [code]false[/code] when no frame has arrived or the mapping is unusable.
			</description>
		</method>
		<method name="calibrate_reference_pose">
			<return type="bool" />
			<param index="0" name="skeleton" type="Skeleton3D" />
			<description>
				Makes the rig's current bone poses its reference pose while the performer's reference stays the Axis T-pose, so no performer or stream is needed. For a rig whose rest is not a T-pose (an A-pose, say): pose it into a T-pose, call this, and put it back. Returns [code]false[/code] when the mapping is unusable.
			</description>
		</method>
		<method name="clear_calibration">
			<return type="void" />
			<description>
				Forgets the calibration: the Axis T-pose maps onto the rig's rest pose again.
			</description>
		</method>
		<method name="clear_mapping">
			<return type="void" />
			<description>
				Empties [member bone_map].
			</description>
		</method>
		<method name="get_axis_bone_names" qualifiers="static">
			<return type="PackedStringArray" />
			<param index="0" name="skeleton_kind" type="int" enum="AxisMocapReceiver.SkeletonKind" default="0" />
			<description>
				All 59 bone names of [param skeleton_kind] (pass the receiver's [member AxisMocapReceiver.skeleton_kind]): the keys [member bone_map] accepts for that stream. Axis Studio has [code]Neck1[/code], Axis Neuron has [code]Spine3[/code].
			</description>
		</method>
		<method name="get_body_bone_names" qualifiers="static">
			<return type="PackedStringArray" />
			<param index="0" name="skeleton_kind" type="int" enum="AxisMocapReceiver.SkeletonKind" default="0" />
			<description>
				The bones of [param skeleton_kind] that are not part of a hand's fingers (switched by [member enable_body]).
			</description>
		</method>
		<method name="get_hand_bone_names" qualifiers="static">
			<return type="PackedStringArray" />
			<param index="0" name="left" type="bool" />
			<param index="1" name="skeleton_kind" type="int" enum="AxisMocapReceiver.SkeletonKind" default="0" />
			<description>
				The finger bones of the left or right hand (switched by [member enable_left_hand] and [member enable_right_hand]).
			</description>
		</method>
		<method name="get_preset_names" qualifiers="static">
			<return type="PackedStringArray" />
			<description>
				Names of the [method auto_map] presets, by index.
			</description>
		</method>
		<method name="get_target_bone" qualifiers="const">
			<return type="String" />
			<param index="0" name="axis_bone" type="String" />
			<description>
				The rig bone that [param axis_bone] drives, or an empty string.
			</description>
		</method>
		<method name="is_calibrated" qualifiers="const">
			<return type="bool" />
			<description>
				Whether [member calibration] holds a calibration.
			</description>
		</method>
		<method name="set_target_bone">
			<return type="void" />
			<param index="0" name="axis_bone" type="String" />
			<param index="1" name="target_bone" type="String" />
			<description>
				Makes [param axis_bone] drive the rig bone [param target_bone]; an empty [param target_bone] removes the entry.
			</description>
		</method>
		<method name="validate" qualifiers="const">
			<return type="PackedStringArray" />
			<param index="0" name="skeleton" type="Skeleton3D" />
			<param index="1" name="skeleton_kind" type="int" default="-1" />
			<description>
				Human-readable problems of the mapping for a stream of [param skeleton_kind] (an [enum AxisMocapReceiver.SkeletonKind]; [code]-1[/code]: the kind the map was made for, [member source_skeleton]), empty when there are none: the map was made for the other skeleton kind, a required bone (Hips, Spine, Head, arms, legs) not mapped, a name that is not an Axis bone, a target that is not a bone of [param skeleton], a target bone used twice, and broken parent order (an Axis bone's target not below the target of its mapped Axis ancestor). Pass [code]null[/code] to check only what does not need the rig.
			</description>
		</method>
	</methods>
	<members>
		<member name="bone_map" type="Dictionary" setter="set_bone_map" getter="get_bone_map" default="{}">
			Axis bone name ([String]) to rig bone name ([String]). Axis bones without an entry fold into their mapped neighbours (for example Neck1 into Head).
		</member>
		<member name="calibration" type="PackedFloat32Array" setter="set_calibration" getter="get_calibration" default="PackedFloat32Array()">
			The reference poses recorded by [method calibrate], in an opaque layout. Empty: the Axis T-pose maps onto the rig's rest.
		</member>
		<member name="enable_body" type="bool" setter="set_enable_body" getter="get_enable_body" default="true">
			Drive the body (everything but the fingers). When off, the modifier does not touch those bones: they keep what an [AnimationPlayer] or another modifier sets (or the reference pose with [member AxisMocapModifier3D.reset_undriven_bones]).
		</member>
		<member name="enable_left_hand" type="bool" setter="set_enable_left_hand" getter="get_enable_left_hand" default="true">
			Drive the left hand's fingers. When off, the modifier does not touch them (see [member enable_body]), e.g. to let a hand animation play.
		</member>
		<member name="enable_right_hand" type="bool" setter="set_enable_right_hand" getter="get_enable_right_hand" default="true">
			Drive the right hand's fingers. When off, the modifier does not touch them (see [member enable_body]).
		</member>
		<member name="facing_yaw" type="float" setter="set_facing_yaw" getter="get_facing_yaw" default="0.0">
			A yaw in degrees about the character's up, on top of the detected [member rig_frame]. The detection already handles rigs that face -Z or +-X, so leave it at 0 unless the character comes out turned (then 180 or +-90), or to turn the motion on purpose.
		</member>
		<member name="filter_beta" type="float" setter="set_filter_beta" getter="get_filter_beta" default="0.0">
			One-Euro filter speed coefficient: how much the cutoff rises with speed (higher keeps fast motion sharper).
		</member>
		<member name="filter_enabled" type="bool" setter="set_filter_enabled" getter="get_filter_enabled" default="false">
			Smooth the incoming rotations and Hips position with a One-Euro filter before retargeting (removes jitter at the cost of a little lag).
		</member>
		<member name="filter_min_cutoff" type="float" setter="set_filter_min_cutoff" getter="get_filter_min_cutoff" default="1.0">
			One-Euro filter cutoff at rest, in Hz: lower removes more jitter and adds more lag.
		</member>
		<member name="floor_offset" type="float" setter="set_floor_offset" getter="get_floor_offset" default="0.0">
			Metres added to the Hips height.
		</member>
		<member name="hips_mode" type="int" setter="set_hips_mode" getter="get_hips_mode" enum="MocapSkeleton.HipsMode" default="2">
			How the performer's Hips translation reaches the rig.
		</member>
		<member name="hips_scale" type="float" setter="set_hips_scale" getter="get_hips_scale" default="1.0">
			An extra factor on the Hips translation away from the reference position, after [member hips_mode] (for example to exaggerate or damp travel). Root motion ([member root_motion]) is scaled with it.
		</member>
		<member name="interpolation_delay" type="float" setter="set_interpolation_delay" getter="get_interpolation_delay" default="0.0">
			Seconds of deliberate delay used to interpolate between received frames, so that 60 Hz mocap looks smooth at higher frame rates. 0 shows the newest frame as it is. A little above one frame interval plus the network jitter (about 0.025 s at 60 Hz) works well. At most 0.5 s (the frames a modifier holds, 32, span 0.53 s at 60 Hz); longer values are clamped.
		</member>
		<member name="lock_horizontal" type="bool" setter="set_lock_horizontal" getter="get_lock_horizontal" default="false">
			Drop the horizontal (X and Z) part of the Hips translation: the rig walks on the spot.
		</member>
		<member name="lock_vertical" type="bool" setter="set_lock_vertical" getter="get_lock_vertical" default="false">
			Drop the vertical part of the Hips translation.
		</member>
		<member name="mirror" type="bool" setter="set_mirror" getter="get_mirror" default="false">
			Swap left and right: the rig moves like the performer's mirror image.
		</member>
		<member name="rig_frame" type="int" setter="set_rig_frame" getter="get_rig_frame" enum="MocapSkeleton.RigFrame" default="0">
			How the character's frame (its left, up and forward in the skeleton's space) is found; the performer's motion is applied in that frame. [constant RIG_FRAME_AUTO] works for Blender armatures, rigs facing -Z or +-X and scaled armatures; [member AxisMocapModifier3D.detected_rig_frame] shows the result. Use another value when the result is wrong, e.g. for a rig whose rest pose is not standing.
		</member>
		<member name="reference_pose" type="int" setter="set_reference_pose" getter="get_reference_pose" enum="MocapSkeleton.ReferencePose" default="0">
			The rig's reference pose, which the performer's reference pose (the Axis T-pose, or a calibrated pose) maps to. [constant REFERENCE_AUTO] uses the calibrated rig pose when there is one, else the automatic T-pose when the rig's rest is not a T-pose (its upper arms more than 15 degrees off the T-pose, as in an A-pose), else the rest. [member AxisMocapModifier3D.detected_reference] shows what was chosen and why.
		</member>
		<member name="root_motion" type="bool" setter="set_root_motion" getter="get_root_motion" default="false">
			Put the horizontal Hips motion and the facing direction on the rig's root bone (an ancestor of the mapped Hips named "Root"); the Hips keep the same world transform.
		</member>
		<member name="source_skeleton" type="int" setter="set_source_skeleton" getter="get_source_skeleton" enum="AxisMocapReceiver.SkeletonKind" default="0" deprecated="The receiver's [member AxisMocapReceiver.skeleton_kind] decides which skeleton the stream uses.">
			The skeleton kind the bone map was made for (the mapping editor sets it from the receiver; it is stored but not shown). When driving, the names in [member bone_map] are read as bones of the receiver's [member AxisMocapReceiver.skeleton_kind]; if that differs from this, the modifier and [method validate] warn that the map should be made again.
		</member>
	</members>
	<constants>
		<constant name="HIPS_OFF" value="0" enum="HipsMode">
			The Hips stay at their reference position; only rotations are applied.
		</constant>
		<constant name="HIPS_ON" value="1" enum="HipsMode">
			The Hips move as the performer's do, metre for metre.
		</constant>
		<constant name="HIPS_SCALED" value="2" enum="HipsMode">
			The performer's Hips motion scaled by the ratio of the rig's Hips height to the performer's, so feet stay planted on rigs of a different size.
		</constant>
		<constant name="RIG_FRAME_AUTO" value="0" enum="RigFrame">
			From the rest pose (up from Hips to Head, left from the right thigh to the left thigh, forward from the two), squared to the model root's axes when within 30 degrees of them, so a slightly leaning rest pose does not tilt the motion. Falls back to [constant RIG_FRAME_MODEL_ROOT] when Hips, Head and the thighs (or arms) are not mapped, or when the rest pose's up is more than 30 degrees from every axis of the model (not a standing pose).
		</constant>
		<constant name="RIG_FRAME_REST_POSE" value="1" enum="RigFrame">
			From the rest pose exactly as it is, not squared to the model's axes (for a rig standing at an angle in its own model).
		</constant>
		<constant name="RIG_FRAME_MODEL_ROOT" value="2" enum="RigFrame">
			The model root's axes: +Y up, the character facing +Z (the glTF and [SkeletonProfileHumanoid] convention), through the node transforms between the skeleton and the model root. Ignores the rest pose.
		</constant>
		<constant name="RIG_FRAME_SKELETON" value="3" enum="RigFrame">
			The raw skeleton space, +Y up, facing +Z, ignoring the node transforms' rotation (the behaviour before rig frames). Combine with [member facing_yaw] for rigs built in code.
		</constant>
		<constant name="REFERENCE_AUTO" value="0" enum="ReferencePose">
			The calibrated rig pose when there is one; else the automatic T-pose when the rest is not a T-pose; else the rest.
		</constant>
		<constant name="REFERENCE_REST" value="1" enum="ReferencePose">
			The rig's rest as it is, even when it is an A-pose or a calibration holds a rig pose (the calibration's performer pose still counts).
		</constant>
		<constant name="REFERENCE_AUTOMATIC_T_POSE" value="2" enum="ReferencePose">
			A T-pose computed from the rig itself: each bone's rest turned by the shortest rotation (its roll about its own axis kept) that points it as the same Axis bones point in the Axis T-pose: arms and hands straight out to the character's left and right, legs straight down, the spine and neck up, fingers straight along the hand, the thumb as Axis holds it. Hips, shoulders, feet and head keep their rest. Overrides a calibration's rig pose.
		</constant>
		<constant name="REFERENCE_CALIBRATED" value="3" enum="ReferencePose">
			The rig pose stored by [method calibrate] or [method calibrate_reference_pose] (as [constant REFERENCE_AUTO] does when there is one); until something is calibrated, the default reference, with a warning.
		</constant>
	</constants>
</class>
