@tool
extends RefCounted
## The data model of the live Calc plot: a fixed-size ring of (time, x/y/z) samples, of which the
## plot shows those in the last `window_seconds` before the newest one.
##
## Sized once (window × max_rate) so that pushing a sample never allocates.

var window_seconds: float
var _times: PackedFloat64Array
var _values: PackedVector3Array
var _head := 0  # index of the next write
var _count := 0
var _visible_cache := -1  # visible_count(), or -1 after a push


func _init(p_window_seconds: float = 10.0, max_rate_hz: float = 240.0) -> void:
	window_seconds = p_window_seconds
	var capacity := maxi(2, ceili(p_window_seconds * max_rate_hz) + 1)
	_times.resize(capacity)
	_values.resize(capacity)


func capacity() -> int:
	return _times.size()


func clear() -> void:
	_head = 0
	_count = 0
	_visible_cache = -1


## Appends a sample. Times must not go backwards; a sample older than the newest is dropped
## (returns false) so the plot never folds back on itself.
func push(time: float, value: Vector3) -> bool:
	if _count > 0 and time < newest_time():
		return false
	_times[_head] = time
	_values[_head] = value
	_head = (_head + 1) % _times.size()
	_count = mini(_count + 1, _times.size())
	_visible_cache = -1
	return true


## Samples held, including those that have scrolled out of the window.
func stored_count() -> int:
	return _count


func newest_time() -> float:
	return _times[(_head - 1 + _times.size()) % _times.size()] if _count > 0 else 0.0


## Number of samples inside the window, oldest first from index 0.
func visible_count() -> int:
	if _visible_cache >= 0:
		return _visible_cache
	var start := newest_time() - window_seconds
	var n := 0
	# Walk back from the newest; times are monotonic, so stop at the first one outside.
	while n < _count and _time_back(n) >= start:
		n += 1
	_visible_cache = n
	return n


## Sample i of the visible window (0 = oldest visible).
func time_at(i: int) -> float:
	return _times[_index_visible(i)]


func value_at(i: int) -> Vector3:
	return _values[_index_visible(i)]


## [min, max] over x, y and z of the visible samples; [-1, 1] when there is nothing to show.
func value_range() -> Vector2:
	var n := visible_count()
	if n == 0:
		return Vector2(-1.0, 1.0)
	var lo := INF
	var hi := -INF
	for i in n:
		var v: Vector3 = _values[_index_visible(i)]
		lo = minf(lo, minf(v.x, minf(v.y, v.z)))
		hi = maxf(hi, maxf(v.x, maxf(v.y, v.z)))
	if is_equal_approx(lo, hi):
		lo -= 0.5
		hi += 0.5
	return Vector2(lo, hi)


func _time_back(n: int) -> float:
	return _times[(_head - 1 - n + 2 * _times.size()) % _times.size()]


func _index_visible(i: int) -> int:
	var n := visible_count()
	assert(i >= 0 and i < n)
	return (_head - n + i + 2 * _times.size()) % _times.size()
