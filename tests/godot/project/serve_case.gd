# Base class of the tests that stream from the CLI simulator `bin/axis-mocap serve` over loopback:
# starts it, finds free ports, and kills what it started when the test ends.
extends "res://test_case.gd"

var servers: Array[int] = []


func cli() -> String:
	return ProjectSettings.globalize_path("res://").path_join("../../../bin/axis-mocap").simplify_path()


func free_tcp_port() -> int:
	var server := TCPServer.new()
	server.listen(0, "127.0.0.1")
	var port := server.get_local_port()
	server.stop()
	return port


## Starts `axis-mocap` with `args`; returns its pid (<= 0 when it did not start).
func serve(args: PackedStringArray) -> int:
	var pid := OS.create_process(cli(), args)
	if pid > 0:
		servers.append(pid)
	return pid


func _exit_tree() -> void:
	for pid in servers:
		OS.kill(pid)
