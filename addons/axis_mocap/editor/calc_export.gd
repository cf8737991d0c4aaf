@tool
extends RefCounted
## The panel's Export CSV: every Calc frame of one avatar, taken through a lossless Calc tap
## (AxisMocapReceiver.open_calc_tap) into an AxisMocapCalcCsv, the C++ writer of `axis-mocap csv`.
## pump() may run at any rate (once per editor redraw): frames wait in the tap in between, so a
## slow redraw loses none; the tap's overflow count says when it waited too long.

var csv := AxisMocapCalcCsv.new()
var avatar := -1

var _receiver: AxisMocapReceiver
var _tap := -1


## Follows `p_avatar` of `p_receiver` from now on. Another receiver or avatar starts a new file.
func follow(p_receiver: AxisMocapReceiver, p_avatar: int) -> void:
	if p_receiver == _receiver and p_avatar == avatar and _tap >= 0:
		return
	if p_receiver != _receiver or p_avatar != avatar:
		csv.clear()
	close()
	_receiver = p_receiver
	avatar = p_avatar
	if _receiver != null and avatar >= 0:
		_tap = _receiver.open_calc_tap(avatar)


## Keeps every frame that arrived since the last call; returns how many.
func pump() -> int:
	if _tap < 0 or not is_instance_valid(_receiver):
		return 0
	return csv.capture_calc_tap(_receiver, _tap)


## Stops taking frames (the kept ones stay for write()).
func close() -> void:
	if _tap >= 0 and is_instance_valid(_receiver):
		_receiver.close_calc_tap(_tap)
	_tap = -1


## Frames the tap lost because pump() was not called for too long (0 normally).
func lost() -> int:
	if _tap < 0 or not is_instance_valid(_receiver):
		return 0
	return _receiver.get_calc_tap_overflows(_tap)


func frame_count() -> int:
	return csv.get_frame_count()


func write(path: String, skeleton: AxisMocapReceiver.SkeletonKind, avatar_name: String) -> Error:
	return csv.write(path, skeleton, maxi(0, avatar), avatar_name)
