@tool
extends RefCounted
## Keeps the Calc frames of one avatar seen by the dock (bounded, oldest dropped) and writes them
## as CSV with the same columns as the core's CsvWriter (src/core/io/csv_writer.h, used by the
## CLI): Timestamp, Avatar-Index, Avatar-Name, Frame-Index, then per body part the fields present
## in the frame's mask, in Axis Studio's CSV order, named "<Bone>-<Field>-<axis>":
## Sensor-Lost, Sensor-Quat-x/y/z/w, Sensor-Gyro, Sensor-Acce, Joint-Velo, Joint-Posi, Bone-Quat.
## (The C++ layer binds no CSV writer, so this mirrors it for get_calc_frame() samples.)

const CalcSampler := preload("res://addons/axis_mocap/editor/calc_sampler.gd")

const PREFIX: Array[String] = ["Timestamp", "Avatar-Index", "Avatar-Name", "Frame-Index"]
const MASK_LOST := 0x80
## [column stem, get_calc_frame() key, components, mask bit]
const FIELDS: Array[Array] = [
	["Sensor-Quat", "sensor_quat", ["x", "y", "z", "w"], 0x02],
	["Sensor-Gyro", "gyro", ["x", "y", "z"], 0x04],
	["Sensor-Acce", "accel", ["x", "y", "z"], 0x08],
	["Joint-Velo", "velocity", ["x", "y", "z"], 0x10],
	["Joint-Posi", "position", ["x", "y", "z"], 0x20],
	["Bone-Quat", "bone_quat", ["x", "y", "z", "w"], 0x40],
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


## The fields in the frame: its mask when the receiver reports one (Axis Studio), else all.
static func field_mask(frame: Dictionary) -> int:
	return int(frame.get("mask", 0xFE)) & 0xFF


static func header(bone_names: PackedStringArray, part_count: int, mask: int = 0xFE) -> PackedStringArray:
	var cols := PackedStringArray(PREFIX)
	for part in part_count:
		var bone := bone_names[part] if part < bone_names.size() else "Part%d" % part
		if mask & MASK_LOST:
			cols.append("%s-Sensor-Lost" % bone)
		for field: Array in FIELDS:
			if mask & int(field[3]):
				for axis: String in field[2]:
					cols.append("%s-%s-%s" % [bone, field[0], axis])
	return cols


static func row(
	frame: Dictionary, time: float, part_count: int, avatar_index: int, avatar_name: String, mask: int = 0xFE
) -> PackedStringArray:
	var cells := PackedStringArray(
		["%.6f" % time, str(avatar_index), _text(avatar_name), str(frame.get("frame_index", 0))]
	)
	var lost: Variant = frame.get("lost", null)
	for part in part_count:
		if mask & MASK_LOST:
			var lost_value := 0
			if lost is PackedInt32Array and part < (lost as PackedInt32Array).size():
				lost_value = (lost as PackedInt32Array)[part]
			cells.append(str(lost_value))
		for field: Array in FIELDS:
			if not (mask & int(field[3])):
				continue
			if (field[2] as Array).size() == 4:
				var q: Variant = CalcSampler.quaternion_of(frame, field[1], part)
				var qq: Quaternion = q if q != null else Quaternion.IDENTITY
				cells.append_array(PackedStringArray([_num(qq.x), _num(qq.y), _num(qq.z), _num(qq.w)]))
			else:
				var v: Variant = CalcSampler.vector_of(frame, field[1], part)
				var vv: Vector3 = v if v != null else Vector3.ZERO
				cells.append_array(PackedStringArray([_num(vv.x), _num(vv.y), _num(vv.z)]))
	return cells


## Writes every kept frame, timestamps in seconds from the first. Like the core writer, frames
## whose layout (mask, part count) differs from the first one's are left out; returns OK or the
## FileAccess error.
func write(path: String, bone_names: PackedStringArray, avatar_index: int = 0, avatar_name: String = "") -> Error:
	var file := FileAccess.open(path, FileAccess.WRITE)
	if file == null:
		return FileAccess.get_open_error()
	if not _frames.is_empty():
		var mask := field_mask(_frames[0])
		var parts := CalcSampler.part_count(_frames[0])
		file.store_line(",".join(header(bone_names, parts, mask)))
		for i in _frames.size():
			if field_mask(_frames[i]) != mask or CalcSampler.part_count(_frames[i]) != parts:
				continue
			file.store_line(",".join(row(_frames[i], _times[i] - _times[0], parts, avatar_index, avatar_name, mask)))
	file.close()
	return OK


static func _num(x: float) -> String:
	return str(x) if is_finite(x) else ""


## Quoted when it holds a comma, quote or line break, as the core writer does.
static func _text(text: String) -> String:
	if text.contains(",") or text.contains('"') or text.contains("\n") or text.contains("\r"):
		return '"' + text.replace('"', '""') + '"'
	return text
