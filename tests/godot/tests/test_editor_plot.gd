# The Calc plot's data model (a 10 s ring buffer), the sampler that feeds it from
# AxisMocapReceiver.get_calc_frame(), and the dock's CSV export (AxisMocapCalcCsv, the C++ writer
# of `axis-mocap csv`).
extends "res://test_case.gd"

const PlotBuffer := preload("res://addons/axis_mocap/editor/plot_buffer.gd")
const CalcSampler := preload("res://addons/axis_mocap/editor/calc_sampler.gd")
const CalcPlot := preload("res://addons/axis_mocap/editor/calc_plot.gd")


func test_buffer_keeps_the_last_ten_seconds() -> void:
	var buffer := PlotBuffer.new(10.0, 240.0)
	check_eq(buffer.visible_count(), 0, "empty")
	check_eq(buffer.value_range(), Vector2(-1, 1), "default range when empty")
	# 30 s at 60 Hz: more than the window, less than the capacity (2401).
	for i in 1801:
		buffer.push(i / 60.0, Vector3(sin(i * 0.01), float(i), -float(i)))
	check_eq(buffer.stored_count(), 1801, "all samples stored")
	check_eq(buffer.visible_count(), 601, "samples from 20 s to 30 s inclusive")
	check_near(buffer.time_at(0), 20.0, 1e-9, "oldest visible")
	check_near(buffer.time_at(600), 30.0, 1e-9, "newest visible")
	var ascending := true
	for i in range(1, buffer.visible_count()):
		ascending = ascending and buffer.time_at(i) > buffer.time_at(i - 1)
	check(ascending, "visible samples run oldest to newest")
	var newest := buffer.value_at(600)
	check(newest.is_equal_approx(Vector3(sin(1800 * 0.01), 1800.0, -1800.0)), "newest value: %s" % str(newest))
	var r := buffer.value_range()
	check_near(r.x, -1800.0, 1e-6, "range minimum over x, y, z of the window")
	check_near(r.y, 1800.0, 1e-6, "range maximum")
	check(not buffer.push(29.0, Vector3.ZERO), "a sample older than the newest is refused")
	check_eq(buffer.visible_count(), 601, "and not stored")


func test_buffer_wraps_around() -> void:
	var buffer := PlotBuffer.new(1.0, 10.0)  # capacity 11
	check_eq(buffer.capacity(), 11, "capacity = window x rate + 1")
	for i in 100:
		buffer.push(i * 0.05, Vector3(i, 0, 0))  # 20 Hz: twice the planned rate
	check_eq(buffer.stored_count(), 11, "the ring holds its capacity")
	check_eq(buffer.visible_count(), 11, "the window is cut by the capacity here")
	check_eq(buffer.value_at(10).x, 99.0, "newest")
	check_eq(buffer.value_at(0).x, 89.0, "oldest kept")
	buffer.clear()
	check_eq(buffer.visible_count(), 0, "clear")


## The trace is drawn as one segment per pair of neighbouring samples, each from one sample's
## point to the next one's: a wide polyline thinned to nothing where the trace turned sharply and
## left short vertical strokes. Here a zig-zag from the bottom to the top edge at every sample, the
## sharpest turn there is.
func test_plot_trace_is_a_segment_between_each_pair_of_samples() -> void:
	var buffer := PlotBuffer.new(10.0, 240.0)
	var rate := 12.0  # a slow editor redraw: few samples, far apart
	var samples := int(buffer.window_seconds * rate) + 1
	var amplitude := 5.0
	for i in samples:
		buffer.push(i / rate, Vector3(0.0, amplitude if i % 2 == 1 else -amplitude, 1.0))
	var n := buffer.visible_count()
	check_eq(n, samples, "the whole window is visible")
	var plot := Rect2(56, 4, 530, 330)
	var origin := Vector2(buffer.newest_time() - buffer.window_seconds, -amplitude)
	var span := Vector2(buffer.window_seconds, 2.0 * amplitude)
	var segments := CalcPlot.trace_segments(buffer, 1, origin, span, plot)
	if not check_eq(segments.size(), 2 * (n - 1), "two points per segment, n - 1 segments"):
		return
	var joined := true
	for k in n - 1:
		var x0 := plot.position.x + float(k) / float(n - 1) * plot.size.x
		var x1 := plot.position.x + float(k + 1) / float(n - 1) * plot.size.x
		var y0 := plot.end.y if k % 2 == 0 else plot.position.y
		var y1 := plot.position.y if k % 2 == 0 else plot.end.y
		joined = (
			joined
			and segments[2 * k].is_equal_approx(Vector2(x0, y0))
			and segments[2 * k + 1].is_equal_approx(Vector2(x1, y1))
		)
	check(joined, "segment k runs from sample k's point to sample k + 1's, edge to edge")
	var flat := CalcPlot.trace_segments(buffer, 2, Vector2(origin.x, 0.0), Vector2(span.x, 2.0), plot)
	check_near(flat[0].y, plot.get_center().y, 1e-3, "another axis: z = 1 of 0..2 is mid-height")
	check_eq(CalcPlot.trace_segments(PlotBuffer.new(), 0, origin, span, plot).size(), 0, "no samples, no trace")


func _frame(index: int, parts: int, offset: float) -> Dictionary:
	var accel := PackedVector3Array()
	var position := PackedVector3Array()
	var gyro := PackedVector3Array()
	var velocity := PackedVector3Array()
	var sensor_quat := PackedVector4Array()
	var bone_quat := PackedVector4Array()
	var lost := PackedInt32Array()
	for p in parts:
		accel.append(Vector3(p, offset, -p))
		position.append(Vector3(p * 0.1, 1.0 + offset, 0.5))
		gyro.append(Vector3(0.1, 0.2, 0.3))
		velocity.append(Vector3(-1, -2, -3))
		sensor_quat.append(Vector4(0, 0, 0, 1))
		bone_quat.append(Vector4(0.5, 0.5, 0.5, 0.5))
		lost.append(1 if p == 2 else 0)
	return {"frame_index": index, "accel": accel, "position": position, "gyro": gyro, "velocity": velocity,
			"sensor_quat": sensor_quat, "bone_quat": bone_quat, "lost": lost}


func test_sampler_picks_part_and_quantity_once_per_frame() -> void:
	var sampler := CalcSampler.new()
	sampler.select(0, 3, 0)  # avatar 0, body part 3, acceleration
	check_eq(sampler.quantity_key(), "accel", "quantity 0 is acceleration")
	check(sampler.sample_frame(_frame(10, 59, 0.5), 1.0), "a new frame is sampled")
	check(not sampler.sample_frame(_frame(10, 59, 0.7), 1.1), "the same frame index is not sampled twice")
	check(sampler.sample_frame(_frame(11, 59, 0.7), 1.2), "the next frame is")
	check_eq(sampler.buffer.visible_count(), 2, "two samples")
	check_eq(sampler.buffer.value_at(1), Vector3(3, 0.7, -3), "body part 3's acceleration")
	sampler.select(0, 5, 3)  # position of part 5
	check_eq(sampler.buffer.visible_count(), 0, "a new selection starts a fresh graph")
	check(sampler.sample_frame(_frame(11, 59, 0.7), 2.0), "same frame, new selection: sampled")
	check_eq(sampler.buffer.value_at(0), Vector3(0.5, 1.7, 0.5), "body part 5's position")
	check(not sampler.sample_frame({}, 3.0), "an empty frame (no Calc data) adds nothing")
	check(not sampler.sample_frame(_frame(12, 4, 0.0), 3.0), "a part the frame lacks adds nothing")
	check_eq(CalcSampler.part_count(_frame(1, 59, 0)), 59, "part count")


## Calc frames come from the in-process simulator (simulator_packets = Calc), else from the CLI's
## simulator (`axis-mocap serve --kind calc`) over loopback TCP.
func test_sampler_reads_the_receiver() -> void:
	var receiver := AxisMocapReceiver.new()
	receiver.autostart = false
	receiver.simulate = true
	if &"simulator_packets" in receiver:
		receiver.set(&"simulator_packets", 2)  # SIMULATOR_PACKETS_CALC
	add_child(receiver)
	receiver.start()
	var has_calc := func() -> bool: return not receiver.get_calc_frame(0).is_empty()
	var got: bool = await wait_until(has_calc, 1.0)
	var server_pid := -1
	if not got:
		receiver.stop()
		var cli_path := cli()
		if not FileAccess.file_exists(cli_path):
			skip("no Calc source: the in-process simulator sends none and %s is not built" % cli_path)
			return
		var port := 47200 + randi() % 500
		server_pid = OS.create_process(cli_path, PackedStringArray(["serve", "--tcp", str(port), "--kind", "calc", "--duration", "30"]))
		check(server_pid > 0, "axis-mocap serve started")
		receiver.simulate = false
		receiver.host = "127.0.0.1"
		receiver.port = port
		receiver.start()
		got = await wait_until(has_calc, 10.0)
	if check(got, "a Calc frame arrives"):
		var sampler := CalcSampler.new()
		sampler.select(0, 0, 3)  # Hips position
		var t := 0.0
		var deadline := Time.get_ticks_msec() + 5000
		while sampler.buffer.visible_count() < 10 and Time.get_ticks_msec() < deadline:
			sampler.sample(receiver, t)
			t += 1.0 / 60.0
			await get_tree().process_frame
		check(sampler.buffer.visible_count() >= 10, "ten live samples")
		var hips: Vector3 = sampler.buffer.value_at(sampler.buffer.visible_count() - 1)
		check(hips.y > 0.3 and hips.y < 1.5, "Hips joint position is about a metre up: %s" % str(hips))
		var frame := receiver.get_calc_frame(0)
		check_eq(CalcSampler.part_count(frame), 59, "59 body parts per frame")
	receiver.stop()
	if server_pid > 0:
		OS.kill(server_pid)


func test_csv_export_matches_axis_studio_layout() -> void:
	var csv := AxisMocapCalcCsv.new()
	csv.max_frames = 2
	check(csv.capture(_frame(5, 3, 0.0), 10.0), "frame 5 kept")
	check(not csv.capture(_frame(5, 3, 0.0), 10.1), "a repeated frame is not kept twice")
	check(csv.capture(_frame(6, 3, 0.25), 10.5), "frame 6 kept")
	check(csv.capture(_frame(7, 3, 0.5), 11.0), "frame 7 kept")
	check_eq(csv.get_frame_count(), 2, "bounded: the oldest frame was dropped")
	check(not csv.capture({}, 12.0), "an empty frame (no Calc data) is not kept")
	var path := "user://test_calc_export.csv"
	check_eq(csv.write(path, AxisMocapReceiver.SKELETON_AXIS_STUDIO, 2, "chr, 02"), OK, "written")
	var lines := FileAccess.get_file_as_string(path).strip_edges().split("\n")
	check_eq(lines.size(), 3, "header + two frames")
	var header := lines[0].split(",")
	check_eq(header.size(), 4 + 3 * 21, "4 prefix columns, then 21 per body part (mask 0xFE)")
	check_eq(
		Array(header.slice(0, 9)),
		["Timestamp", "Avatar-Index", "Avatar-Name", "Frame-Index", "Hips-Sensor-Lost",
				"Hips-Sensor-Quat-x", "Hips-Sensor-Quat-y", "Hips-Sensor-Quat-z", "Hips-Sensor-Quat-w"],
		"first columns, as the core CsvWriter names them"
	)
	check(header.has("RightUpLeg-Joint-Posi-y"), "columns are named after the Axis bones")
	check_eq(header[header.size() - 1], "RightLeg-Bone-Quat-w", "last field of the third part")
	# The avatar name holds a comma, so it is quoted; split the row on the quoted field by hand.
	check(lines[2].contains(",\"chr, 02\","), "a name with a comma is quoted: " + lines[2])
	var row := lines[2].replace("\"chr, 02\"", "chr 02").split(",")
	check_eq(row.size(), header.size(), "one cell per column")
	check_eq(row[0], "0.500000", "timestamp from the first exported frame, %.6f as the CLI writes it")
	check_eq(row[1], "2", "avatar index")
	check_eq(row[3], "7", "frame index")
	check_eq(row[header.find("RightUpLeg-Joint-Posi-y")], "1.5", "a position value lands in its column")
	check_eq(row[header.find("RightLeg-Sensor-Lost")], "1", "lost flag of part 2")
	check_eq(row[header.find("RightUpLeg-Sensor-Acce-x")], "1", "acceleration")
	check_eq(row[header.find("Hips-Bone-Quat-w")], "0.5", "bone quaternion w")
	check_eq(row[header.find("Hips-Sensor-Gyro-x")], "0.100000001", "%.9g: the float32 read back bit for bit")

	# A frame with fewer fields (mask without gyro) is written with fewer columns; a frame with
	# another layout after it is left out, as the CLI does.
	var narrow := _frame(1, 1, 0.0)
	narrow["mask"] = 0xFE & ~0x04
	var csv2 := AxisMocapCalcCsv.new()
	csv2.capture(narrow, 0.0)
	csv2.capture(_frame(2, 1, 0.0), 0.1)
	check_eq(csv2.get_frame_count(), 2, "both kept")
	check_eq(csv2.write(path), OK, "written with the default skeleton and avatar")
	var lines2 := FileAccess.get_file_as_string(path).strip_edges().split("\n")
	var header2 := lines2[0].split(",")
	check_eq(header2.size(), 4 + 18, "no Sensor-Gyro columns")
	check(not header2.has("Hips-Sensor-Gyro-x"), "gyro left out")
	check_eq(lines2.size(), 2, "the frame with the wider mask is skipped")
	csv2.clear()
	check_eq(csv2.get_frame_count(), 0, "clear")
	check(csv2.capture(narrow, 1.0), "after clear the same frame index is kept again")
	check_eq(csv2.write("user://no_such_dir/x.csv"), ERR_FILE_CANT_OPEN, "an unwritable path is reported")
	DirAccess.remove_absolute(ProjectSettings.globalize_path(path))


## The same Calc frames through the receiver and the dock's writer, and through `axis-mocap csv`:
## a capture recorded by the CLI is replayed over loopback TCP into an AxisMocapReceiver; every
## frame the writer kept must be the CLI's row for that frame index, cell for cell (but the
## timestamp, which is the test's clock here and the capture's there).
func test_csv_export_equals_the_cli_csv() -> void:
	var cli_path := require_cli()
	if cli_path.is_empty():
		return
	var dir := ProjectSettings.globalize_path("user://")
	var capture := dir.path_join("test_calc_export.cap")
	var cli_csv := dir.path_join("test_calc_export_cli.csv")
	var output := []
	var rc := OS.execute(
		cli_path,
		PackedStringArray(["record", "--sim", "--kind", "calc", "--frames", "90", "--force", "-o", capture]),
		output,
		true
	)
	if not check_eq(rc, 0, "axis-mocap record: %s" % str(output)):
		return
	rc = OS.execute(cli_path, PackedStringArray(["csv", capture, "-o", cli_csv]), output, true)
	if not check_eq(rc, 0, "axis-mocap csv: %s" % str(output)):
		return
	var port := 47700 + randi() % 500
	var server_pid := OS.create_process(cli_path, PackedStringArray(["replay", capture, "--tcp", str(port)]))
	check(server_pid > 0, "axis-mocap replay started")
	var receiver := AxisMocapReceiver.new()
	receiver.autostart = false
	receiver.host = "127.0.0.1"
	receiver.port = port
	add_child(receiver)
	receiver.start()
	var csv := AxisMocapCalcCsv.new()
	var t := 0.0
	var deadline := Time.get_ticks_msec() + 10000
	while csv.get_frame_count() < 30 and Time.get_ticks_msec() < deadline:
		csv.capture(receiver.get_calc_frame(0), t)
		t += 1.0 / 60.0
		await get_tree().process_frame
	var avatar_name := ""
	for a: Dictionary in receiver.get_avatars():
		if int(a.get("index", -1)) == 0:
			avatar_name = String(a.get("name", ""))
	receiver.stop()
	OS.kill(server_pid)
	if not check(csv.get_frame_count() >= 30, "30 replayed frames kept, got %d" % csv.get_frame_count()):
		return
	var path := dir.path_join("test_calc_export_godot.csv")
	check_eq(csv.write(path, AxisMocapReceiver.SKELETON_AXIS_STUDIO, 0, avatar_name), OK, "written")
	var ours := FileAccess.get_file_as_string(path).strip_edges().split("\n")
	var theirs := FileAccess.get_file_as_string(cli_csv).strip_edges().split("\n")
	check_eq(ours[0], theirs[0], "the same header")
	check_eq(ours[0].split(",").size(), 4 + 59 * 21, "59 body parts, mask 0xFE")
	var cli_rows := {}
	for line in theirs.slice(1):
		var cells := line.split(",")
		cli_rows[cells[3]] = cells.slice(1)
	var same := 0
	for line in ours.slice(1):
		var cells := line.split(",")
		var want: Variant = cli_rows.get(cells[3], null)
		if check(want != null, "frame %s is in the CLI's CSV" % cells[3]) and cells.slice(1) == want:
			same += 1
	check_eq(same, ours.size() - 1, "every row equals the CLI's row for its frame index")
	for f in [capture, cli_csv, path]:
		DirAccess.remove_absolute(f)
