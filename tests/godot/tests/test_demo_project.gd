# demo_project/ as a user gets it: the editor opens it with the plugin enabled and the main scene
# open without script errors, and the game, with nothing answering on its port, falls back to the
# built-in simulator within its one-second wait, says so on screen, and moves three performers
# plus the A-pose rig, which points its arms like the T-pose rig of the same avatar. None of it
# prints a warning or an error a user would take for a fault.
# Each check runs the same Godot binary as a child process on the demo project and reads its output;
# the game runs under demo_self_check.gd, which reports what the demo shows.
extends "res://serve_case.gd"

## The main loop of a game run: it opens the demo's main scene and prints AXIS_DEMO_CHECK {json}.
const SELF_CHECK := "demo_self_check.gd"

## What the headless editor and game print on their own, whatever the project: this build has no
## fontconfig, the text server lacks some locales, and --verbose reports the dummy navigation
## servers. Any other WARNING or ERROR line comes from the demo (or an engine class it misuses) and
## would reach a user's Output panel.
const HEADLESS_NOTICES := [
	"compiled without fontconfig",
	"locales are not properly supported",
	"Failed to initialize NavigationServer",
]


func _demo_dir() -> String:
	return ProjectSettings.globalize_path("res://").path_join("../../../demo_project").simplify_path()


func _run_godot(args: PackedStringArray) -> Array:
	var output: Array = []
	var code := OS.execute(OS.get_executable_path(), args, output, true)
	return [code, "\n".join(output)]


## Lines that mean a script or the extension failed, ignoring the headless renderer's noise.
static func _error_lines(log: String) -> PackedStringArray:
	var bad := PackedStringArray()
	for line in log.split("\n"):
		if line.contains("SCRIPT ERROR") or line.contains("Parse Error") or line.contains("Failed to load script") \
				or line.contains("Compile Error") or line.contains("GDExtension is not loaded") \
				or (line.contains("ERROR") and line.to_lower().contains("axis")):
			bad.append(line.strip_edges())
	return bad


## Every WARNING or ERROR line but the headless engine's own notices, with the line after it (where
## it was raised).
static func _warning_lines(log: String) -> PackedStringArray:
	var lines := log.split("\n")
	var found := PackedStringArray()
	for i in lines.size():
		var line := lines[i]
		if not (line.begins_with("WARNING:") or line.begins_with("ERROR:")):
			continue
		if HEADLESS_NOTICES.any(func(notice: String) -> bool: return line.contains(notice)):
			continue
		found.append(line.strip_edges() + (" | " + lines[i + 1].strip_edges() if i + 1 < lines.size() else ""))
	return found


## Runs the game on `port` under the self-check: [exit code, log, its report ({} when none)].
func _run_game(demo: String, port: int) -> Array:
	var harness := ProjectSettings.globalize_path((get_script() as Script).resource_path.get_base_dir().path_join(SELF_CHECK))
	var result := _run_godot(PackedStringArray(["--headless", "--path", demo, "-s", harness, "--", "--port=%d" % port]))
	var report: Dictionary = {}
	for line in String(result[1]).split("\n"):
		if line.begins_with("AXIS_DEMO_CHECK "):
			var parsed: Variant = JSON.parse_string(line.trim_prefix("AXIS_DEMO_CHECK "))
			if parsed is Dictionary:
				report = parsed
	return [result[0], result[1], report]


## Running a project loads only the extensions listed in .godot/extension_list.cfg, which the
## editor writes on its first scan, after plugins were enabled: write it first, as run.sh does.
static func _ensure_extension_list(demo: String) -> void:
	var ext_cfg := demo.path_join(".godot/extension_list.cfg")
	if FileAccess.file_exists(ext_cfg):
		return
	DirAccess.make_dir_recursive_absolute(demo.path_join(".godot"))
	var f := FileAccess.open(ext_cfg, FileAccess.WRITE)
	f.store_line("res://addons/axis_mocap/axis_mocap.gdextension")
	f.close()


func test_editor_opens_demo_with_plugin() -> void:
	if not require_editor_build():
		return
	var demo := _demo_dir()
	if not FileAccess.file_exists(demo.path_join("project.godot")):
		skip("demo_project/ not found at %s" % demo)
		return
	_ensure_extension_list(demo)
	var result := _run_godot(PackedStringArray(["--headless", "--verbose", "--editor", "--path", demo, "--quit-after", "400", "res://main.tscn"]))
	var log: String = result[1]
	var errors := _error_lines(log)
	check(errors.is_empty(), "editor log has no script errors:\n" + "\n".join(errors))
	# XRBodyModifier3D warns once per XRBodyTracker joint the XR mannequin has no bone for.
	check(not log.contains("Couldn't obtain bone"), "the XR mannequin has a bone for every XR body joint")
	var warnings := _warning_lines(log)
	check(warnings.is_empty(), "opening the demo prints no warning or error:\n" + "\n".join(warnings))
	check(log.contains("Axis Mocap: editor plugin ready"), "the plugin started (verbose log)")
	# The dock found the demo's nodes, including the modifiers the @tool mannequins generate.
	check(log.contains("Axis Mocap panel: 1 receiver(s), 4 modifier(s), 1 AnimationPlayer(s)"),
			"the panel sees the open main scene's receiver, four modifiers and the player")


func test_game_falls_back_to_simulator() -> void:
	var demo := _demo_dir()
	if not FileAccess.file_exists(demo.path_join("project.godot")):
		skip("demo_project/ not found at %s" % demo)
		return
	_ensure_extension_list(demo)
	var port := free_tcp_port()
	var result := _run_game(demo, port)
	var log: String = result[1]
	check_eq(int(result[0]), 0, "the demo exits cleanly")
	var errors := _error_lines(log)
	check(errors.is_empty(), "demo log has no script errors:\n" + "\n".join(errors))
	# Falling back to the simulator is the demo's normal start without a suit: nothing to warn about.
	var warnings := _warning_lines(log)
	check(warnings.is_empty(), "running the demo prints no warning or error:\n" + "\n".join(warnings))
	var report: Dictionary = result[2]
	if not check(not report.is_empty(), "the demo printed its self-check line; log tail:\n" + log.right(1500)):
		return
	check(not bool(report.timed_out), "every performer got a pose before the self-check timeout")
	check(bool(report.fell_back), "fell back to the simulator (nothing listens on port %d)" % port)
	check(bool(report.get("xr_tracker_live", false)), "the XR mannequin's body tracker is published with data")
	check(bool(report.simulate) and bool(report.running), "the receiver runs the simulator")
	check_eq((report.avatars as Array).size(), 3, "three simulated performers")
	check(bool(report.note_visible), "the on-screen note is shown")
	check(String(report.note).contains("simulator") and String(report.note).contains(str(port)), "the note says why: " + String(report.note))
	check(String(report.hud).contains("built-in simulator"), "the HUD shows the state: " + String(report.hud))
	var rigs: Dictionary = report.rigs
	var seen_avatars := []
	for name in ["Performer0", "Performer1", "Performer2", "ARig"]:
		if not check(rigs.has(name), "rig %s reported" % name):
			continue
		var r: Dictionary = rigs[name]
		check(bool(r.has_pose), "%s has a pose from the stream" % name)
		check(float(r.moved_deg) > 1.0, "%s moves (left thigh swung %.2f° over 0.8 s)" % [name, float(r.moved_deg)])
		check(float(r.hips_height) > 0.5 and float(r.hips_height) < 1.5, "%s stands on the floor (hips at %.2f m)" % [name, float(r.hips_height)])
		# The toe bones start 3 cm above the sole (their capsules' radius): lower would be through the floor.
		check(float(r.get("lowest_toe", -1.0)) > 0.02, "%s keeps its toes out of the floor (lowest %.3f m)" % [name, float(r.get("lowest_toe", -1.0))])
		check(bool(r.get("modifier_saved", false)), "%s: its AxisMocapModifier3D is a saved node of main.tscn" % name)
		check(bool(r.get("skeleton_saved", false)), "%s: its Skeleton3D comes from a saved mannequin scene" % name)
		check(String(r.get("mapping_path", "")).ends_with(".tres"), "%s: the mapping is a saved MocapSkeleton .tres (%s)" % [name, r.get("mapping_path", "")])
		check(int(r.get("mapped_bones", 0)) >= 20, "%s: the saved mapping maps the body (%d bones)" % [name, int(r.get("mapped_bones", 0))])
		if name != "ARig":
			seen_avatars.append(int(r.avatar))
	seen_avatars.sort()
	check_eq(seen_avatars, [0, 1, 2], "the three performers follow avatars 0, 1, 2")
	# The simulator sends BVH and Calc together: Calc arrives, with Axis Studio's lost flags, and the
	# BVH frames carry a timecode the HUD shows; the selected performer's hips leave a trail.
	check_eq(int(report.get("calc_lost_parts", -1)), 42, "Calc frames arrive alongside BVH (parts flagged lost)")
	check(String(report.get("timecode", "")).begins_with("TC 01:"), "the timecode display runs: " + String(report.get("timecode", "")))
	check(int(report.get("trail_points", 0)) >= 2, "the hips trail has points (%d)" % int(report.get("trail_points", 0)))
	check(float(report.a_rig_arm_vs_performer0_deg) < 15.0,
			"the A-pose rig's upper arm points like Performer0's (%.2f° apart)" % float(report.a_rig_arm_vs_performer0_deg))


## With Axis Studio (here the CLI's simulator, `axis-mocap serve`) answering on the port, the demo
## stays on the live stream: no fallback, no note, three live performers.
func test_game_uses_the_live_stream_when_it_answers() -> void:
	var demo := _demo_dir()
	if not FileAccess.file_exists(demo.path_join("project.godot")) or not FileAccess.file_exists(cli()):
		skip("demo_project/ or bin/axis-mocap not found")
		return
	_ensure_extension_list(demo)
	var port := free_tcp_port()
	var server := serve(PackedStringArray(["serve", "--tcp", str(port), "--avatars", "3", "--duration", "40"]))
	if not check(server > 0, "axis-mocap serve started"):
		return
	# The server must listen before the demo's one-second wait starts.
	if not check(await wait_listening(port), "axis-mocap serve listens on port %d" % port):
		return
	var result := _run_game(demo, port)
	var log: String = result[1]
	var warnings := _warning_lines(log)
	check(warnings.is_empty(), "the demo on the live stream prints no warning or error:\n" + "\n".join(warnings))
	var report: Dictionary = result[2]
	if not check(not report.is_empty(), "the demo printed its self-check line; log tail:\n" + log.right(1500)):
		return
	check(not bool(report.fell_back), "no fallback while the stream answers")
	check(not bool(report.simulate), "the receiver stays on the network")
	check(not bool(report.note_visible), "no fallback note")
	check(String(report.hud).contains("live from 127.0.0.1:%d" % port), "the HUD says live: " + String(report.hud))
	check_eq((report.avatars as Array).size(), 3, "three performers from the stream")
	for name in ["Performer0", "Performer1", "Performer2", "ARig"]:
		var r: Dictionary = (report.rigs as Dictionary).get(name, {})
		check(bool(r.get("has_pose", false)) and float(r.get("moved_deg", 0.0)) > 1.0, "%s moves with the live stream" % name)
