@tool
extends Control
## Scrolling graph of a PlotBuffer: x red, y green, z blue, the last `window_seconds` with the
## newest sample at the right edge, auto-scaled vertically.

const PlotBuffer := preload("res://addons/axis_mocap/editor/plot_buffer.gd")

const AXIS_COLORS: Array[Color] = [Color(0.95, 0.35, 0.35), Color(0.4, 0.9, 0.4), Color(0.4, 0.6, 1.0)]

var buffer: PlotBuffer
var unit := ""
var caption := ""


func _init() -> void:
	custom_minimum_size = Vector2(320, 160)
	clip_contents = true


func _draw() -> void:
	var rect := Rect2(Vector2.ZERO, size)
	draw_rect(rect, Color(0.08, 0.09, 0.11))
	var font := get_theme_default_font()
	var font_size := get_theme_default_font_size()
	if buffer == null or buffer.visible_count() < 2:
		draw_string(
			font,
			Vector2(8, size.y * 0.5),
			"No Calc data yet (%s)." % caption if not caption.is_empty() else "No Calc data yet.",
			HORIZONTAL_ALIGNMENT_LEFT,
			-1,
			font_size,
			Color(0.7, 0.7, 0.7)
		)
		return
	var n := buffer.visible_count()
	var t_end := buffer.newest_time()
	var t_start := t_end - buffer.window_seconds
	var vr := buffer.value_range()
	var pad := (vr.y - vr.x) * 0.08
	var lo := vr.x - pad
	var hi := vr.y + pad
	var margin_left := 56.0
	var plot := Rect2(margin_left, 4, size.x - margin_left - 4, size.y - 22)

	# Grid: zero line and one line per second.
	if lo < 0.0 and hi > 0.0:
		var y0 := _y_of(0.0, lo, hi, plot)
		draw_line(Vector2(plot.position.x, y0), Vector2(plot.end.x, y0), Color(1, 1, 1, 0.25))
	var s := ceilf(t_start)
	while s <= t_end:
		var x := plot.position.x + (s - t_start) / buffer.window_seconds * plot.size.x
		draw_line(Vector2(x, plot.position.y), Vector2(x, plot.end.y), Color(1, 1, 1, 0.06))
		s += 1.0

	for axis in 3:
		draw_multiline(
			trace_segments(buffer, axis, Vector2(t_start, lo), Vector2(buffer.window_seconds, hi - lo), plot),
			AXIS_COLORS[axis],
			1.5,
			true
		)

	var label_color := Color(0.8, 0.8, 0.8)
	draw_string(
		font,
		Vector2(4, plot.position.y + font_size),
		"%.2f" % hi,
		HORIZONTAL_ALIGNMENT_LEFT,
		margin_left - 6,
		font_size,
		label_color
	)
	draw_string(
		font, Vector2(4, plot.end.y), "%.2f" % lo, HORIZONTAL_ALIGNMENT_LEFT, margin_left - 6, font_size, label_color
	)
	var latest := buffer.value_at(n - 1)
	var legend := (
		"%s   x %.3f   y %.3f   z %.3f  %s   (last %d s)"
		% [caption, latest.x, latest.y, latest.z, unit, int(buffer.window_seconds)]
	)
	draw_string(
		font, Vector2(margin_left, size.y - 4), legend, HORIZONTAL_ALIGNMENT_LEFT, plot.size.x, font_size, label_color
	)


## The trace of one axis (0 x, 1 y, 2 z) of the visible samples in `plot`, as the segments
## between neighbouring samples, two points each, for draw_multiline: `origin` is the time and
## value at the plot's left and bottom edges, `span` the time and value ranges it shows.
##
## Not one draw_polyline: a wide polyline moves each point along the mean of its two segments'
## normals, so where the trace turns sharply (an acceleration spike: a few samples, a fifth of
## the plot's height each) its two edges cross and the segments around it thin to nothing; what
## is left were short vertical strokes that looked like gaps in the stream. A segment on its own
## keeps its width at any angle.
static func trace_segments(
	buffer: PlotBuffer, axis: int, origin: Vector2, span: Vector2, plot: Rect2
) -> PackedVector2Array:
	var n := buffer.visible_count()
	var out := PackedVector2Array()
	if n < 2:
		return out
	out.resize(2 * (n - 1))
	var previous := Vector2.ZERO
	for i in n:
		var v := buffer.value_at(i)
		var p := Vector2(
			plot.position.x + (buffer.time_at(i) - origin.x) / span.x * plot.size.x,
			plot.end.y - (v[axis] - origin.y) / span.y * plot.size.y
		)
		if i > 0:
			out[2 * i - 2] = previous
			out[2 * i - 1] = p
		previous = p
	return out


static func _y_of(value: float, lo: float, hi: float, plot: Rect2) -> float:
	return plot.end.y - (value - lo) / (hi - lo) * plot.size.y
