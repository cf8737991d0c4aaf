@tool
extends RefCounted
## Keeps the Calc frames of one avatar seen by the dock (bounded, oldest dropped) and writes them
## as a CSV laid out like Axis Studio's "Calculation Data" export: per body part Lost,
## Sensor-Quat xyzw, Sensor-Gyro xyz, Sensor-Acce xyz, Joint-Velo xyz, Joint-Posi xyz,
## Bone-Quat xyzw, with columns named "<Bone>-<Field>-<axis>" (e.g. Hips-Sensor-Quat-x).

const CalcSampler := preload("res://addons/axis_mocap/editor/calc_sampler.gd")

## [column stem, get_calc_frame() key, components]
const FIELDS: Array[Array] = [
	["Sensor-Quat", "sensor_quat", ["x", "y", "z", "w"]],
	["Sensor-Gyro", "gyro", ["x", "y", "z"]],
	["Sensor-Acce", "accel", ["x", "y", "z"]],
	["Joint-Velo", "velocity", ["x", "y", "z"]],
	["Joint-Posi", "position", ["x", "y", "z"]],
	["Bone-Quat", "bone_quat", ["x", "y", "z", "w"]],
]

var max_frames: int
var _frames: Array[Dictionary] = []
var _times := PackedFloat64Array()
var _last_key: Variant = null


func _init(p_max_frames: int = 60 * 120) -> void:
	max_frames = p_max_frames


func frame_count() -> int:
	return _frames.size()


func clear() -> void:
	_frames.clear()
	_times.clear()
	_last_key = null


## Keeps `frame` (a get_calc_frame() Dictionary) unless it is the frame kept last time.
func capture(frame: Dictionary, time: float) -> bool:
	if frame.is_empty():
		return false
	var key: Variant = frame.get("frame_index", hash(frame.get("position", null)))
	if _last_key != null and key == _last_key:
		return false
	_last_key = key
	# The receiver may reuse its arrays; keep an independent copy.
	_frames.append(frame.duplicate(true))
	_times.append(time)
	if _frames.size() > max_frames:
		_frames.pop_front()
		_times.remove_at(0)
	return true


static func header(bone_names: PackedStringArray, part_count: int) -> PackedStringArray:
	var cols := PackedStringArray(["Frame", "Time"])
	for part in part_count:
		var bone := bone_names[part] if part < bone_names.size() else "Part%d" % part
		cols.append("%s-Lost" % bone)
		for field: Array in FIELDS:
			for axis: String in field[2]:
				cols.append("%s-%s-%s" % [bone, field[0], axis])
	return cols


static func row(frame: Dictionary, time: float, part_count: int) -> PackedStringArray:
	var cells := PackedStringArray([str(frame.get("frame_index", "")), "%.4f" % time])
	var lost: Variant = frame.get("lost", null)
	for part in part_count:
		var lost_value := 0
		if lost is PackedInt32Array and part < (lost as PackedInt32Array).size():
			lost_value = (lost as PackedInt32Array)[part]
		elif lost is PackedByteArray and part < (lost as PackedByteArray).size():
			lost_value = (lost as PackedByteArray)[part]
		cells.append(str(lost_value))
		for field: Array in FIELDS:
			var comps: Array = field[2]
			if comps.size() == 4:
				var q: Variant = CalcSampler.quaternion_of(frame, field[1], part)
				var qq: Quaternion = q if q != null else Quaternion.IDENTITY
				cells.append_array(PackedStringArray([_num(qq.x), _num(qq.y), _num(qq.z), _num(qq.w)]))
			else:
				var v: Variant = CalcSampler.vector_of(frame, field[1], part)
				var vv: Vector3 = v if v != null else Vector3.ZERO
				cells.append_array(PackedStringArray([_num(vv.x), _num(vv.y), _num(vv.z)]))
	return cells


## Writes every kept frame. Returns OK or the FileAccess error.
func write(path: String, bone_names: PackedStringArray) -> Error:
	var parts := 0
	for frame in _frames:
		parts = maxi(parts, CalcSampler.part_count(frame))
	var file := FileAccess.open(path, FileAccess.WRITE)
	if file == null:
		return FileAccess.get_open_error()
	file.store_line(",".join(header(bone_names, parts)))
	for i in _frames.size():
		file.store_line(",".join(row(_frames[i], _times[i] - _times[0], parts)))
	file.close()
	return OK


static func _num(x: float) -> String:
	return "%.6f" % x
