"""End-to-end tests of the network tools on 127.0.0.1: `serve` streams like Axis Studio,
`record` captures, `replay` plays back through the same framer, `csv` and `dump` analyse.
The reference for "identical" is `decode` on the bytes a plain Python client received live."""
import csv
import json
import os
import re
import socket
import subprocess
import threading

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("AXIS_MOCAP_CLI") or os.path.join(ROOT, "bin", "axis-mocap")
TIMEOUT = 60

pytestmark = pytest.mark.skipif(not os.path.exists(CLI), reason="bin/axis-mocap not built")


def run(*args, **kw):
    return subprocess.run([CLI, *args], capture_output=True, timeout=TIMEOUT, **kw)


def start_server(*args):
    """`serve` (or `replay --tcp`) in the background; returns (process, port)."""
    proc = subprocess.Popen([CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    line = proc.stdout.readline().decode()
    assert line.startswith("serving tcp "), line + proc.stderr.read().decode()
    return proc, int(line.rsplit(":", 1)[1])


class RawClient(threading.Thread):
    """Reads everything a TCP server sends until it closes the connection."""

    def __init__(self, port):
        super().__init__(daemon=True)
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT)
        self.data = bytearray()
        self.start()

    def run(self):
        while True:
            chunk = self.sock.recv(65536)
            if not chunk:
                break
            self.data += chunk
        self.sock.close()


def free_udp_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def serve_and_record(tmp_path, *sim_args, frames=120):
    """A live stream received by a raw client and by `record` at the same time (frames: in total)."""
    server, port = start_server("serve", "--tcp", "0", "--frames", str(frames), "--wait-clients", "2", *sim_args)
    client = RawClient(port)
    capture = str(tmp_path / "take.axcap")
    rec = run("record", "127.0.0.1:%d" % port, "-o", capture)
    assert rec.returncode == 0, rec.stderr.decode()
    server.wait(timeout=TIMEOUT)
    client.join(timeout=TIMEOUT)
    live = tmp_path / "live.bin"
    live.write_bytes(bytes(client.data))
    return capture, str(live), rec.stderr.decode()


@pytest.mark.parametrize("kind", ["bvh", "bvh-a", "string", "calc"])
def test_record_replay_decode_is_identical_to_live_decode(tmp_path, kind):
    capture, live, log = serve_and_record(tmp_path, "--kind", kind, "--avatars", "3", "--rate", "240", frames=360)
    assert "record: 360 frames" in log, log
    live_json = run("decode", live)
    assert live_json.returncode == 0
    lines = live_json.stdout.decode().splitlines()
    assert len(lines) == 360
    assert {json.loads(l)["avatar_index"] for l in lines} == {0, 1, 2}

    # The capture's bytes are exactly the live bytes...
    raw = run("replay", capture, "--fast", "--raw", "-")
    assert raw.returncode == 0
    assert raw.stdout == open(live, "rb").read()
    # ...and replaying through the framer prints what a live decode prints.
    replayed = run("replay", capture, "--fast", "--json")
    assert replayed.returncode == 0, replayed.stderr.decode()
    assert replayed.stdout == live_json.stdout
    piped = subprocess.run([CLI, "decode", "-"], input=raw.stdout, capture_output=True, timeout=TIMEOUT)
    assert piped.stdout == live_json.stdout
    # `decode` reads capture files directly, chunk headers and all.
    decoded_capture = run("decode", capture)
    assert decoded_capture.returncode == 0, decoded_capture.stderr.decode()
    assert decoded_capture.stdout == live_json.stdout
    assert "(capture file)" in decoded_capture.stderr.decode()


def test_replay_on_the_network_then_record_again(tmp_path):
    capture, live, _ = serve_and_record(tmp_path, "--kind", "bvh", "--avatars", "2", "--rate", "240", frames=120)
    server, port = start_server("replay", capture, "--tcp", "0", "--wait-clients", "1")
    second = str(tmp_path / "second.axcap")
    rec = run("record", "127.0.0.1:%d" % port, "-o", second)
    assert rec.returncode == 0, rec.stderr.decode()
    server.wait(timeout=TIMEOUT)
    a = run("replay", capture, "--fast").stdout
    b = run("replay", second, "--fast").stdout
    assert len(a.splitlines()) == 120
    assert a == b


def test_csv_from_a_calc_capture_has_axis_studio_columns(tmp_path):
    capture, live, _ = serve_and_record(tmp_path, "--kind", "calc", "--avatars", "2", "--rate", "120", frames=60)
    out = tmp_path / "calc.csv"
    res = run("csv", capture, "-o", str(out))
    assert res.returncode == 0, res.stderr.decode()
    rows = list(csv.reader(open(out, newline="")))
    header = rows[0]
    assert header[:4] == ["Timestamp", "Avatar-Index", "Avatar-Name", "Frame-Index"]
    for column in ["Hips-Sensor-Quat-x", "Hips-Joint-Posi-y", "Hips-Sensor-Acce-z", "LeftHand-Bone-Quat-w",
                   "RightFoot-Sensor-Lost", "Head-Sensor-Gyro-x"]:
        assert column in header
    assert len(header) == 4 + 59 * 21
    assert len(rows) == 1 + 60
    # Values agree with the JSON decode of the same frames.
    frames = [json.loads(l) for l in run("decode", live).stdout.decode().splitlines()]
    posi_y = header.index("Hips-Joint-Posi-y")
    acce_x = header.index("LeftHand-Sensor-Acce-x")
    left_hand = 39
    for row, frame in zip(rows[1:], frames):
        assert int(row[1]) == frame["avatar_index"]
        assert int(row[3]) == frame["frame_index"]
        assert float(row[posi_y]) == pytest.approx(frame["bones"][0]["position"][1], rel=1e-7)
        assert float(row[acce_x]) == pytest.approx(frame["bones"][left_hand]["accel"][0], rel=1e-7, abs=1e-12)
    times = [float(r[0]) for r in rows[1:]]
    assert times == sorted(times)


def test_csv_live_over_udp_bvh_columns(tmp_path):
    port = free_udp_port()
    out = tmp_path / "bvh.csv"
    csv_proc = subprocess.Popen([CLI, "csv", "--udp", str(port), "--frames", "40", "-o", str(out)],
                                stderr=subprocess.PIPE)
    server = subprocess.Popen([CLI, "serve", "--udp", "127.0.0.1:%d" % port, "--rate", "240", "--duration", "20",
                               "--order", "ZXY"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        csv_proc.wait(timeout=TIMEOUT)
    finally:
        server.terminate()
        server.wait(timeout=TIMEOUT)
    assert csv_proc.returncode == 0, csv_proc.stderr.read().decode()
    rows = list(csv.reader(open(out, newline="")))
    header = rows[0]
    assert header[4:10] == ["Hips-Xposition", "Hips-Yposition", "Hips-Zposition", "Hips-Yrotation",
                            "Hips-Xrotation", "Hips-Zrotation"]
    assert len(header) == 4 + 354
    assert len(rows) == 41
    indices = [int(r[3]) for r in rows[1:]]
    assert indices == list(range(indices[0], indices[0] + 40))


def dump_of_serve(seconds, *serve_args):
    """`dump` for `seconds` of what `serve *serve_args` streams over TCP."""
    server, port = start_server("serve", "--tcp", "0", "--duration", "30", *serve_args)
    try:
        return run("dump", "127.0.0.1:%d" % port, "--duration", str(seconds))
    finally:
        server.terminate()
        server.wait(timeout=TIMEOUT)


def test_dump_prints_live_stats_and_joint_values():
    res = dump_of_serve(2.3, "--avatars", "2", "--names", "Alice,Bob", "--rate", "90")
    out = res.stdout.decode()
    assert res.returncode == 0
    assert "event connected" in out
    assert 'avatar 0 "Alice" bvh active' in out
    assert 'avatar 1 "Bob" bvh active' in out
    assert "Hips pos" in out and "fps" in out
    assert out.count("--- ") >= 2


def test_dump_counts_bvh_and_calc_of_one_avatar_apart():
    rate = 90
    res = dump_of_serve(3.3, "--kind", "bvh+calc", "--rate", str(rate))
    assert res.returncode == 0
    stream = r"([\d.]+) fps, (\d+) frames, (\d+) missing, jitter ([\d.]+) ms"
    lines = re.findall(r'avatar 0 "chr00" bvh\+calc active: %s; calc %s;' % (stream, stream), res.stdout.decode())
    assert len(lines) >= 2, res.stdout.decode()
    fps, frames, missing, _, calc_fps, calc_frames, calc_missing, _ = lines[-1]
    # Counted together the two kinds read twice the rate; a quarter of it leaves room for a busy
    # machine and still tells the two apart.
    assert abs(float(fps) - rate) < rate / 4
    assert abs(float(calc_fps) - rate) < rate / 4
    assert abs(int(frames) - int(calc_frames)) <= 1  # a BVH and its Calc frame go out together
    assert int(missing) == 0 and int(calc_missing) == 0


def test_bad_inputs_fail_with_a_message(tmp_path):
    res = run("replay", str(tmp_path / "missing.axcap"))
    assert res.returncode == 1
    assert b"cannot open" in res.stderr
    res = run("serve", "--kind", "nonsense")
    assert res.returncode == 2
    assert b"unknown --kind" in res.stderr
    res = run("record")
    assert res.returncode == 2
    res = run("serve", "--bvh", str(tmp_path / "missing.bvh"), "--tcp", "0")
    assert res.returncode == 1


def test_serve_sends_bvh_and_calc_together(tmp_path):
    capture, live, log = serve_and_record(tmp_path, "--kind", "bvh+calc", "--avatars", "2", "--rate", "240", frames=80)
    lines = [json.loads(l) for l in run("decode", live).stdout.decode().splitlines()]
    assert len(lines) == 80
    # Per tick and avatar: its BVH frame, then its Calc frame of the same index.
    assert [l["kind"] for l in lines[:4]] == ["bvh", "calc", "bvh", "calc"]
    assert [(l["avatar_index"], l["frame_index"]) for l in lines[:4]] == [(0, 0), (0, 0), (1, 0), (1, 0)]
    calc = next(l for l in lines if l["kind"] == "calc")
    assert sum(b["lost"] for b in calc["bones"]) == 42
