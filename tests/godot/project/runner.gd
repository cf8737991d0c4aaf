# Runs the test_* methods of one or more test scripts (paths after `--`) and prints one line per
# test, then "RESULT <passed> <failed> <skipped>". Started by ../run.sh, one Godot process per file.
extends SceneTree


func _initialize() -> void:
	_run.call_deferred()


func _run() -> void:
	var passed := 0
	var failed := 0
	var skipped := 0
	for path in OS.get_cmdline_user_args():
		var script: GDScript = load(path)
		if script == null or not script.can_instantiate():
			print("FAIL %s: cannot load the script" % path)
			failed += 1
			continue
		var names: Array[String] = []
		for method in script.get_script_method_list():
			var name: String = method["name"]
			if name.begins_with("test_") and not names.has(name):
				names.append(name)
		names.sort()
		if names.is_empty():
			print("FAIL %s: no test_* methods" % path)
			failed += 1
		for name in names:
			var test = script.new()
			test.name = name
			root.add_child(test)
			var started := Time.get_ticks_msec()
			await test.call(name)
			var ms := Time.get_ticks_msec() - started
			var label := "%s::%s" % [path.get_file().get_basename(), name]
			if not test.failures.is_empty():
				failed += 1
				print("FAIL %s (%d ms)" % [label, ms])
				for message in test.failures:
					print("    - " + message)
			elif test.skipped_reason != "":
				skipped += 1
				print("SKIP %s: %s" % [label, test.skipped_reason])
			else:
				passed += 1
				print("PASS %s (%d ms)" % [label, ms])
			root.remove_child(test)
			test.free()
			await process_frame
	print("RESULT %d %d %d" % [passed, failed, skipped])
	quit(1 if failed > 0 else 0)
