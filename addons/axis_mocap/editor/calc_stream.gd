@tool
extends RefCounted
## The panel's lossless Calc input: every Calc frame of one avatar, through two Calc taps of the
## receiver (AxisMocapReceiver.open_calc_tap: AxisMocapCalcTap handles, which close their taps when
## dropped), one kept in an AxisMocapCalcCsv (the C++ writer of `axis-mocap csv`) for Export CSV,
## one handed to the plot. pump() may run at any rate (once per editor redraw): frames wait in the
## taps in between, so a slow redraw loses none; lost() says when a tap waited too long.

var csv := AxisMocapCalcCsv.new()
var avatar := -1

var _receiver: AxisMocapReceiver
var _csv_tap: AxisMocapCalcTap
var _plot_tap: AxisMocapCalcTap


## Follows `p_avatar` of `p_receiver` from now on. Another receiver or avatar starts a new file.
func follow(p_receiver: AxisMocapReceiver, p_avatar: int) -> void:
	if p_receiver == _receiver and p_avatar == avatar and _csv_tap != null and _csv_tap.is_open():
		return
	if p_receiver != _receiver or p_avatar != avatar:
		csv.clear()
	close()
	_receiver = p_receiver
	avatar = p_avatar
	if _receiver != null and avatar >= 0:
		_csv_tap = _receiver.open_calc_tap(avatar)
		_plot_tap = _receiver.open_calc_tap(avatar)


## Keeps every frame that arrived since the last call for the export, and returns them for the
## plot (AxisMocapCalcTap.take_frames() Dictionaries, oldest first).
func pump() -> Array[Dictionary]:
	if _csv_tap == null:
		return []
	csv.capture_calc_tap(_csv_tap)
	return _plot_tap.take_frames()


## Stops taking frames (the kept ones stay for write()). Dropping the handles closes their taps.
func close() -> void:
	_csv_tap = null
	_plot_tap = null


## Frames the export's tap lost because pump() was not called for too long (0 normally).
func lost() -> int:
	return _csv_tap.get_overflows() if _csv_tap != null else 0


func frame_count() -> int:
	return csv.get_frame_count()


func write(path: String, skeleton: AxisMocapReceiver.SkeletonKind, avatar_name: String) -> Error:
	return csv.write(path, skeleton, maxi(0, avatar), avatar_name)
