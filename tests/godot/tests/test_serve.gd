# AxisMocapReceiver over real loopback TCP and UDP against the CLI simulator `bin/axis-mocap serve`.
extends "res://serve_case.gd"


func test_tcp_connects_streams_calc_and_survives_a_server_restart() -> void:
	if not FileAccess.file_exists(cli()):
		skip("bin/axis-mocap is not built")
		return
	var port := free_tcp_port()
	var args := PackedStringArray(["serve", "--tcp", str(port), "--host", "127.0.0.1", "--kind", "calc", "--rate", "60"])
	var pid := serve(args)
	check(pid > 0, "serve started")
	var receiver := AxisMocapReceiver.new()
	receiver.port = port
	receiver.reconnect_interval = 0.1
	receiver.stale_timeout = 0.3
	receiver.emit_calc_frames = true
	var connected := record_signal(receiver.connected)
	var disconnected := record_signal(receiver.disconnected)
	var added := record_signal(receiver.avatar_added)
	var lost := record_signal(receiver.avatar_lost)
	var calc := record_signal(receiver.calc_frame_received)
	add_child(receiver)
	check(await wait_until(func(): return connected.size() == 1, 10.0), "connected to serve over TCP")
	check(await wait_until(func(): return added.size() == 1, 5.0), "avatar added")
	check(await wait_until(func(): return calc.size() >= 3, 5.0), "calc_frame_received fired (%d)" % calc.size())
	if calc.size() > 0:
		check_eq(calc[0], [0], "calc_frame_received(index)")
	var frame := receiver.get_calc_frame(0)
	check(not frame.is_empty(), "get_calc_frame returns data")
	if not frame.is_empty():
		var n: int = frame["bone_quat"].size()
		check(n > 0, "body parts in the calc frame")
		for key in ["sensor_quat", "gyro", "accel", "velocity", "position", "lost"]:
			check_eq(frame[key].size(), n, key + " has one entry per body part")
		check(frame["bone_quat"] is PackedVector4Array, "quaternions as PackedVector4Array")
		check(frame["position"] is PackedVector3Array, "positions as PackedVector3Array")
	check(receiver.is_source_connected(), "TCP connected")

	OS.kill(pid)
	check(await wait_until(func(): return disconnected.size() >= 1, 5.0), "disconnected when the server goes away")
	check(await wait_until(func(): return lost.size() >= 1, 5.0), "avatar_lost after stale_timeout")
	if lost.size() > 0:
		check_eq(lost[0], [0, "chr00"], "avatar_lost arguments")
	check(receiver.is_running(), "still running (reconnecting)")

	serve(args)
	check(await wait_until(func(): return connected.size() == 2, 10.0), "reconnected after the server restarted")
	check(await wait_until(func(): return added.size() == 2, 5.0), "avatar added again")


func test_udp_receives_datagrams() -> void:
	if not FileAccess.file_exists(cli()):
		skip("bin/axis-mocap is not built")
		return
	var receiver := AxisMocapReceiver.new()
	receiver.transport = AxisMocapReceiver.TRANSPORT_UDP
	receiver.host = "127.0.0.1"
	receiver.port = 0 # any free port; read it back from the stats
	add_child(receiver)
	check(receiver.is_running(), "UDP receiver bound")
	var port: int = receiver.get_stats()["bound_port"]
	check(port > 0, "bound_port reported (%d)" % port)
	serve(PackedStringArray(["serve", "--udp", "127.0.0.1:%d" % port, "--rate", "60", "--names", "udp_performer"]))
	check(await wait_until(func(): return receiver.get_avatars().size() == 1, 10.0), "avatar over UDP")
	if receiver.get_avatars().size() == 1:
		check_eq(receiver.get_avatars()[0]["name"], "udp_performer", "avatar name from the datagrams")
	check(await wait_until(func(): return receiver.get_stats()["frames"] >= 10, 5.0), "frames over UDP")
