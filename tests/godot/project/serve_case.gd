# Base class of the tests that stream from the CLI simulator `bin/axis-mocap serve` over loopback:
# starts it, finds free ports, and kills what it started when the test ends.
extends "res://test_case.gd"

var servers: Array[int] = []


func free_tcp_port() -> int:
	var server := TCPServer.new()
	server.listen(0, "127.0.0.1")
	var port := server.get_local_port()
	server.stop()
	return port


## Waits (bounded) until something accepts TCP connections on 127.0.0.1:`port`, such as a server
## serve() started; true once it does. A refused attempt leaves StreamPeerTCP in STATUS_ERROR, where
## connect_to_host() fails with an engine error (ERR_ALREADY_IN_USE) every call until
## disconnect_from_host() resets it: each retry starts from a reset probe.
func wait_listening(port: int, timeout_s: float = 5.0) -> bool:
	var probe := StreamPeerTCP.new()
	var connected := func() -> bool:
		probe.poll()
		match probe.get_status():
			StreamPeerTCP.STATUS_CONNECTED:
				return true
			StreamPeerTCP.STATUS_CONNECTING:
				return false
		probe.disconnect_from_host()
		probe.connect_to_host("127.0.0.1", port)
		return false
	var listening := await wait_until(connected, timeout_s)
	probe.disconnect_from_host()
	return listening


## Starts `axis-mocap` with `args`; returns its pid (<= 0 when it did not start).
func serve(args: PackedStringArray) -> int:
	var pid := OS.create_process(cli(), args)
	if pid > 0:
		servers.append(pid)
	return pid


func _exit_tree() -> void:
	for pid in servers:
		OS.kill(pid)
