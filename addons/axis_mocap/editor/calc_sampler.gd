@tool
extends RefCounted
## Picks one body part's x/y/z for one quantity out of AxisMocapReceiver.get_calc_frame() and
## feeds new frames (never the same one twice) into a PlotBuffer.

const PlotBuffer := preload("res://addons/axis_mocap/editor/plot_buffer.gd")

## [label, get_calc_frame() key, unit]
const QUANTITIES: Array[Array] = [
	["Acceleration", "accel", "m/s²"],
	["Gyro (angular velocity)", "gyro", "rad/s"],
	["Velocity", "velocity", "m/s"],
	["Position", "position", "m"],
]

var avatar := 0
var body_part := 0
var quantity := 0  # index into QUANTITIES
var buffer: PlotBuffer

var _last_frame_key: Variant = null


func _init(p_buffer: PlotBuffer = null) -> void:
	buffer = p_buffer if p_buffer != null else PlotBuffer.new()


func quantity_key() -> String:
	return QUANTITIES[quantity][1]


func quantity_unit() -> String:
	return QUANTITIES[quantity][2]


## Changing what is plotted starts a fresh graph.
func select(p_avatar: int, p_body_part: int, p_quantity: int) -> void:
	if p_avatar == avatar and p_body_part == body_part and p_quantity == quantity:
		return
	avatar = p_avatar
	body_part = p_body_part
	quantity = clampi(p_quantity, 0, QUANTITIES.size() - 1)
	buffer.clear()
	_last_frame_key = null


## Reads the receiver's newest Calc frame for the selected avatar and pushes it at `time` if it
## is a frame not seen before. Returns true when a sample was added.
func sample(receiver: AxisMocapReceiver, time: float) -> bool:
	if receiver == null:
		return false
	var frame := receiver.get_calc_frame(avatar)
	return sample_frame(frame, time)


func sample_frame(frame: Dictionary, time: float) -> bool:
	if frame.is_empty():
		return false
	var key: Variant = frame.get("frame_index", null)
	if key == null:
		# Without a frame counter, an unchanged value set is taken to be the same frame.
		key = hash(frame.get(quantity_key(), null))
	if _last_frame_key != null and key == _last_frame_key:
		return false
	var value: Variant = vector_of(frame, quantity_key(), body_part)
	if value == null:
		return false
	_last_frame_key = key
	return buffer.push(time, value)


## Body part `part` of the packed array `frame[key]` as a Vector3, or null when absent.
## Accepts PackedVector3Array (one entry per part) and flat PackedFloat32Array (3 floats per part).
static func vector_of(frame: Dictionary, key: String, part: int) -> Variant:
	var data: Variant = frame.get(key, null)
	if data is PackedVector3Array:
		var a: PackedVector3Array = data
		if part >= 0 and part < a.size():
			return a[part]
		return null
	if data is PackedFloat32Array:
		var f: PackedFloat32Array = data
		var i := part * 3
		if part >= 0 and i + 2 < f.size():
			return Vector3(f[i], f[i + 1], f[i + 2])
	if data is Array:
		var arr: Array = data
		if part >= 0 and part < arr.size() and arr[part] is Vector3:
			return arr[part]
	return null


## Body part `part` of a quaternion array (sensor_quat, bone_quat) as x, y, z, w.
static func quaternion_of(frame: Dictionary, key: String, part: int) -> Variant:
	var data: Variant = frame.get(key, null)
	if data is PackedVector4Array:
		var a: PackedVector4Array = data
		if part >= 0 and part < a.size():
			var v: Vector4 = a[part]
			return Quaternion(v.x, v.y, v.z, v.w)
		return null
	if data is PackedFloat32Array:
		var f: PackedFloat32Array = data
		var i := part * 4
		if part >= 0 and i + 3 < f.size():
			return Quaternion(f[i], f[i + 1], f[i + 2], f[i + 3])
	if data is Array:
		var arr: Array = data
		if part >= 0 and part < arr.size() and arr[part] is Quaternion:
			return arr[part]
	return null


## Number of body parts in a calc frame.
static func part_count(frame: Dictionary) -> int:
	var pos: Variant = frame.get("position", null)
	if pos is PackedVector3Array:
		return (pos as PackedVector3Array).size()
	if pos is PackedFloat32Array:
		return (pos as PackedFloat32Array).size() / 3
	var lost: Variant = frame.get("lost", null)
	if lost is PackedInt32Array:
		return (lost as PackedInt32Array).size()
	return 0
