"""End-to-end tests of `axis-mocap command` (remote control of Axis Studio, protocol.md §14)
against `axis-mocap serve` on 127.0.0.1, plus a Python stand-in for Axis Studio over UDP.
Round-trip times measured on loopback are printed (run pytest with -s to see them)."""
import json
import os
import socket
import statistics
import struct
import subprocess
import threading
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("AXIS_MOCAP_CLI") or os.path.join(ROOT, "bin", "axis-mocap")
TIMEOUT = 60

pytestmark = pytest.mark.skipif(not os.path.exists(CLI), reason="bin/axis-mocap not built")


def run(*args):
    return subprocess.run([CLI, *args], capture_output=True, timeout=TIMEOUT)


class Server:
    def __init__(self, *args):
        self.proc = subprocess.Popen([CLI, "serve", "--tcp", "0", *args], stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE)
        line = self.proc.stdout.readline().decode()
        assert line.startswith("serving tcp "), line + self.proc.stderr.read().decode()
        self.target = "127.0.0.1:%d" % int(line.rsplit(":", 1)[1])

    def close(self):
        self.proc.terminate()
        self.proc.wait(timeout=TIMEOUT)


@pytest.fixture
def serve(request):
    servers = []

    def start(*args):
        servers.append(Server(*args))
        return servers[-1].target

    yield start
    for s in servers:
        s.close()


def replies(result):
    return [json.loads(line) for line in result.stdout.decode().splitlines()]


def test_zero_position_prints_response_then_result_and_exits_0(serve):
    target = serve()
    rtt, wall = [], []
    for _ in range(10):
        began = time.perf_counter()
        res = run("command", target, "zero-position")
        wall.append((time.perf_counter() - began) * 1000)
        assert res.returncode == 0, res.stderr.decode()
        lines = replies(res)
        assert [l["stage"] for l in lines] == ["response", "result"]
        assert lines[0]["id"] == lines[1]["id"]
        assert lines[1]["command"] == "ZeroPosition"
        assert lines[1]["code"] == 0
        rtt.append(lines[1]["elapsed_ms"])
    print("\ncommand round trip on loopback (request sent -> Result received), 10 runs: median %.3f ms, "
          "max %.3f ms; whole `axis-mocap command` process (connect, send, reply, exit): median %.1f ms"
          % (statistics.median(rtt), max(rtt), statistics.median(wall)))


def test_calibrate_prints_the_progress_sequence(serve):
    target = serve("--calibration-step", "5")
    res = run("command", target, "calibrate")
    assert res.returncode == 0, res.stderr.decode()
    lines = replies(res)
    assert lines[0]["stage"] == "response"
    assert lines[-1]["stage"] == "result" and lines[-1]["code"] == 0
    progress = lines[1:-1]
    assert progress[0]["step"] == "PreparePoses" and len(progress[0]["poses"]) == 2
    steps = [p["step"] for p in progress[1:]]
    assert steps.count("PreparePose") == 6 and steps.count("PoseCollect") == 8
    countdown = [p["value"] for p in progress if p["step"] == "PreparePose"]
    assert countdown == [3, 2, 1, 3, 2, 1]
    assert [p["value"] for p in progress if p["step"] == "PoseCollect"][-1] == 100
    print("\ncalibration of 2 poses at 5 ms per step: Result after %.1f ms" % lines[-1]["elapsed_ms"])


def test_recording_a_take_writes_a_capture_and_prints_the_notifications(serve, tmp_path):
    target = serve("--take-dir", str(tmp_path))
    start = run("command", target, "start-recording", "--take", "scene_1")
    assert start.returncode == 0, start.stderr.decode()
    notes = [l for l in replies(start) if l["stage"] == "notify"]
    assert [n["notify"] for n in notes] == ["RecordStarted"]
    assert notes[0]["take_name"] == "scene_1" and notes[0]["take_dir"] == str(tmp_path)
    time.sleep(0.3)
    again = run("command", target, "start-recording", "--take", "scene_2")
    assert again.returncode == 1 and replies(again)[-1]["code"] != 0
    stop = run("command", target, "stop-recording")
    assert stop.returncode == 0, stop.stderr.decode()
    notes = [l for l in replies(stop) if l["stage"] == "notify"]
    assert [n["notify"] for n in notes] == ["RecordStoped", "RecordFinished"]
    path = os.path.join(notes[1]["take_dir"], notes[1]["take_name"] + "." + notes[1]["suffix"])
    assert os.path.isfile(path)
    decoded = run("decode", path)
    assert decoded.returncode == 0, decoded.stderr.decode()
    assert len(decoded.stdout.splitlines()) >= 5  # 300 ms at 60 Hz
    assert not os.path.exists(tmp_path / "scene_2.axcap")


def test_a_refusing_server_gives_its_code_and_exit_1(serve):
    target = serve("--commands", "refuse", "--refuse-code", "9")
    res = run("command", target, "start-capture")
    assert res.returncode == 1
    lines = replies(res)
    assert lines[-1]["stage"] == "result" and lines[-1]["code"] == 9 and lines[-1]["message"]


def test_a_silent_server_times_out_with_no_reply(serve):
    target = serve("--commands", "silent")
    began = time.perf_counter()
    res = run("command", target, "zero-position", "--timeout", "200")
    assert res.returncode == 1
    lines = replies(res)
    assert [l["stage"] for l in lines] == ["no_reply"]
    assert lines[0]["elapsed_ms"] >= 200
    assert "no reply" in res.stderr.decode()
    assert time.perf_counter() - began < TIMEOUT


def test_no_server_and_bad_arguments_fail_clearly():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    res = run("command", "127.0.0.1:%d" % port, "zero-position", "--timeout", "300")
    assert res.returncode == 1
    assert "could not connect" in res.stderr.decode()
    assert run("command", "127.0.0.1:7001", "fly").returncode == 2
    assert run("command", "nonsense", "zero-position").returncode == 2
    assert run("command", "127.0.0.1:7001", "zero-position", "--timeout", "-5").returncode == 2
    assert run("command", "127.0.0.1:7001").returncode == 2


def frame_message(text):
    body = text.encode()
    return struct.pack("<HHI", 0xD4DF, 0x004A, len(body)) + body + struct.pack("<H", 0xE4DF)


def test_udp_commands_are_datagrams_and_replies_come_back_to_the_receive_port():
    studio = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    studio.bind(("127.0.0.1", 0))
    studio.settimeout(TIMEOUT)
    got = {}

    def answer():
        data, sender = studio.recvfrom(65536)
        got["data"] = data
        token, subtype, n = struct.unpack_from("<HHI", data)
        request = json.loads(data[8:8 + n])
        got["request"] = request
        reply = {"Type": "Response", "Command": request["Command"], "Index": request["Index"]}
        result = dict(reply, Type="Result", Code=0, Message="", TimeStamp=0.0)
        # Garbage and a reply for another request around the real ones: ignored.
        studio.sendto(b"\x00\x01garbage" + frame_message(json.dumps(dict(reply, Index=request["Index"] ^ 1))),
                      sender)
        studio.sendto(frame_message(json.dumps(reply)) + frame_message(json.dumps(result)), sender)

    t = threading.Thread(target=answer, daemon=True)
    t.start()
    res = run("command", "127.0.0.1:%d" % studio.getsockname()[1], "zero-position", "--udp", "0",
              "--avatar", "chr00")
    t.join(timeout=TIMEOUT)
    studio.close()
    assert res.returncode == 0, res.stderr.decode()
    assert got["data"][:4] == b"\xdf\xd4\x4a\x00" and got["data"][-2:] == b"\xdf\xe4"
    assert got["request"]["Type"] == "Command" and got["request"]["AvatarName"] == "chr00"
    assert [l["stage"] for l in replies(res)] == ["response", "result"]


def test_serve_answers_udp_commands_sent_to_its_command_port():
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    local = probe.getsockname()[1]
    probe.close()
    proc = subprocess.Popen([CLI, "serve", "--udp", "127.0.0.1:%d" % local], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    try:
        assert proc.stdout.readline().decode().startswith("serving udp to ")
        line = proc.stdout.readline().decode()
        assert line.startswith("commands udp "), line
        target = line.split()[-1]
        res = run("command", target, "zero-position", "--udp", str(local))
        assert res.returncode == 0, res.stderr.decode()
        lines = replies(res)
        assert [l["stage"] for l in lines] == ["response", "result"] and lines[1]["code"] == 0
        print("\nUDP command round trip on loopback: %.3f ms" % lines[1]["elapsed_ms"])
    finally:
        proc.terminate()
        proc.wait(timeout=TIMEOUT)
