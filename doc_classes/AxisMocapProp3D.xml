<?xml version="1.0" encoding="UTF-8" ?>
<class name="AxisMocapProp3D" inherits="Node3D" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://raw.githubusercontent.com/godotengine/godot/master/doc/class.xsd">
	<brief_description>
		Follows one prop (rigid body) that Axis Studio tracks.
	</brief_description>
	<description>
		Every process frame it sets its [member Node3D.transform] to the rigid body [member rigid_body_id] of avatar [member avatar], as the newest generation C frame of the [member receiver] reports it (see [method AxisMocapReceiver.get_rigid_bodies]): metres, in the same space as [method AxisMocapReceiver.get_bone_global_transform]. Make it a sibling of the skeleton driven from the same receiver so that both share a parent frame.
		When the newest frame does not carry the body, the node keeps its last transform and [method is_tracking] returns [code]false[/code] (Axis Studio never says that a prop is gone). Which Axis Studio setting sends props is not known; the built-in simulator sends one with [member AxisMocapReceiver.simulator_prop].
	</description>
	<tutorials>
	</tutorials>
	<methods>
		<method name="is_tracking" qualifiers="const">
			<return type="bool" />
			<description>
				True when the newest frame carried the rigid body, so the transform is current.
			</description>
		</method>
	</methods>
	<members>
		<member name="avatar" type="int" setter="set_avatar" getter="get_avatar" default="0">
			The avatar index the rigid body belongs to (rigid bodies are per avatar). The same range as [member AxisMocapModifier3D.avatar_index].
		</member>
		<member name="receiver" type="NodePath" setter="set_receiver" getter="get_receiver" default="NodePath(&quot;&quot;)">
			Path (relative to this node) of the [AxisMocapReceiver] to read the rigid body from.
		</member>
		<member name="rigid_body_id" type="int" setter="set_rigid_body_id" getter="get_rigid_body_id" default="1">
			The id of the rigid body to follow, as Axis Studio numbers them.
		</member>
	</members>
</class>
