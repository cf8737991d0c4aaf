# Benchmark (printed, not asserted: machines are noisy) of the multiplayer relay with real
# processes: this process is the stage (8 or 32 simulated performers at 120 Hz, an ENet server on
# loopback), 1, 4 or 16 headless viewer processes (res://relay_viewer.gd) drive a rig each. Per run:
# bytes on the wire per performer per frame and viewer (ENet's own count of what the stage's host
# sent, with and without its range-coder compression; the raw Axis frame is 1,480 bytes), the
# stage's main-thread cost per viewer against the same stage with no viewer (the same-process
# baseline), its network-thread cost, the added send -> applied latency of a viewer's rig against
# the stage's own rig for the same frame (p50, p99; wall clock, same machine), and frames lost per
# viewer. AXIS_RELAY_BENCH=full adds 16 viewers at 32 performers and compression for every run.
extends "res://relay_case.gd"

const RATE := 120
const WINDOW_S := 3.0


func percentile(values: PackedFloat64Array, p: float) -> float:
	if values.is_empty():
		return -1.0
	values.sort()
	return values[mini(values.size() - 1, int(p * float(values.size())))]


## One configuration; returns its figures.
func run(performers: int, viewers: int, compress: bool) -> Dictionary:
	if start_stage(false, compress, performers, RATE) == 0:
		return {}
	var enet := get_multiplayer().multiplayer_peer as ENetMultiplayerPeer
	await wait_until(func(): return receiver.get_avatars().size() >= performers, 5.0)
	var dir := ProjectSettings.globalize_path("user://relay_bench")
	DirAccess.make_dir_recursive_absolute(dir)
	var stop_file := dir.path_join("stop_%d" % OS.get_process_id())
	DirAccess.remove_absolute(stop_file)
	var outs := []
	for i in viewers:
		var out := dir.path_join("v%d_%d.json" % [i, OS.get_process_id()])
		DirAccess.remove_absolute(out)
		outs.append(out)
		spawn_viewer(enet.host.get_local_port(), out, 60.0,
				["--stop-file", stop_file] + (["--compress"] if compress else []))
	if viewers > 0:
		await wait_until(func(): return get_multiplayer().get_peers().size() >= viewers, 40.0)
	await wait_until(func(): return false, 1.0) # every viewer has its roster and is streaming
	enet.host.pop_statistic(ENetConnection.HOST_TOTAL_SENT_DATA) # resets the counters
	enet.host.pop_statistic(ENetConnection.HOST_TOTAL_SENT_PACKETS)
	var s0 := receiver.get_stats()
	var process_ms := PackedFloat64Array()
	var until := Time.get_ticks_msec() + int(WINDOW_S * 1000.0)
	while Time.get_ticks_msec() < until:
		await get_tree().process_frame
		process_ms.append(Performance.get_monitor(Performance.TIME_PROCESS) * 1000.0)
	var sent_bytes := enet.host.pop_statistic(ENetConnection.HOST_TOTAL_SENT_DATA)
	var sent_datagrams := enet.host.pop_statistic(ENetConnection.HOST_TOTAL_SENT_PACKETS)
	var s1 := receiver.get_stats()
	var figures := {
		"performers": performers, "viewers": viewers, "compress": compress,
		"packets": int(s1["relay_sent"]) - int(s0["relay_sent"]),
		"send_ms": float(s1["relay_send_ms"]) - float(s0["relay_send_ms"]),
		"net_thread_ms": float(s1["thread_cpu_ms"]) - float(s0["thread_cpu_ms"]),
		"process_ms_median": percentile(process_ms, 0.5),
		"overflows": int(s1["relay_send_overflows"]),
	}
	var packets: int = figures["packets"]
	figures["bytes_per_frame"] = float(sent_bytes) / float(packets * viewers) if packets > 0 and viewers > 0 else 0.0
	figures["datagrams_per_frame"] = float(sent_datagrams) / float(packets * viewers) if packets > 0 and viewers > 0 else 0.0
	# The viewers finish and report.
	var f := FileAccess.open(stop_file, FileAccess.WRITE)
	f.close()
	await wait_until(func(): return outs.all(func(p): return FileAccess.file_exists(p)), 30.0)
	await wait_frames(5)
	var latencies := PackedFloat64Array()
	var lost := PackedInt64Array()
	for out in outs:
		var result = JSON.parse_string(FileAccess.get_file_as_string(out)) if FileAccess.file_exists(out) else null
		if result == null:
			lost.append(-1)
			continue
		var timeline: Array = result["timeline"]
		lost.append(int(timeline[timeline.size() - 1][2]) if timeline.size() > 0 else -1)
		var applied: Dictionary = result["applied"]
		for key in applied:
			if stage_samples.has(int(key)):
				latencies.append((float(applied[key]) - float(stage_samples[int(key)][2])) * 1000.0)
	figures["latency_p50_ms"] = percentile(latencies, 0.5)
	figures["latency_p99_ms"] = percentile(latencies, 0.99)
	figures["latency_samples"] = latencies.size()
	figures["lost_per_viewer"] = lost
	await stop_stage()
	kill_viewers()
	return figures


func test_bench_relay() -> void:
	set_main_loop_fps(120)
	var full := OS.get_environment("AXIS_RELAY_BENCH") == "full"
	var configs := [[8, 0, false], [8, 1, false], [8, 1, true], [8, 4, false], [8, 16, false],
			[32, 0, false], [32, 1, false], [32, 1, true], [32, 4, false]]
	if full:
		configs.append_array([[8, 4, true], [8, 16, true], [32, 4, true], [32, 16, false], [32, 16, true]])
	var baseline := {}
	for c in configs:
		var fig: Dictionary = await run(c[0], c[1], c[2])
		if fig.is_empty():
			check(false, "the stage could not start for %s" % str(c))
			continue
		var base: float = baseline.get(c[0], fig["process_ms_median"])
		if c[1] == 0:
			baseline[c[0]] = fig["process_ms_median"]
			print("    (%d performers, no viewer: main thread %.3f ms per frame (baseline), network thread %.0f ms per s)"
					% [c[0], fig["process_ms_median"], fig["net_thread_ms"] / WINDOW_S])
			continue
		var per_viewer := (float(fig["process_ms_median"]) - base) / float(c[1])
		print(("    (%d performers x %d viewer(s)%s: %.1f B per performer per frame per viewer (raw 1480 B: %.1fx), "
				+ "%.2f datagrams; stage main thread %.3f ms per frame = %.2fx the baseline, %+.3f ms per viewer, "
				+ "send_bytes %.1f us per packet; network thread %.0f ms per s; added latency p50 %.2f ms, p99 %.2f ms "
				+ "(%d frames); frames lost per viewer %s)")
				% [c[0], c[1], ", range coder" if c[2] else "", fig["bytes_per_frame"],
				1480.0 / maxf(1.0, fig["bytes_per_frame"]), fig["datagrams_per_frame"], fig["process_ms_median"],
				float(fig["process_ms_median"]) / maxf(0.001, base), per_viewer,
				float(fig["send_ms"]) * 1000.0 / maxf(1.0, float(fig["packets"])), fig["net_thread_ms"] / WINDOW_S,
				fig["latency_p50_ms"], fig["latency_p99_ms"], fig["latency_samples"], str(fig["lost_per_viewer"])])
		check(fig["packets"] > 0, "the stage sent pose packets")
		check_eq(fig["overflows"], 0, "the stage's outbox never overflowed")
