"""Issue 22: a capture plays back the same through every consumer. One capture source
(src/core/sim/capture_source.h) feeds decode, replay --json, replay --raw, replay --tcp,
replay --udp and serve --capture, so a half frame left at a reconnect is never spliced, a
UDP capture from several senders arrives whole, damage is reported (exit status 3) on every
path, and --fast / --speed pace the network replays too.

The captures are made by `record` itself from real loopback senders: a TCP server that drops
the connection in the middle of a frame, and three UDP senders whose frames are split over two
datagrams each, interleaved. Network replays are received by `record` again, then decoded."""
import json
import os
import re
import shutil
import socket
import struct
import subprocess
import sys
import threading
import time

import pytest

from test_decode import bvh_frame, random_values
from test_net_cli import CLI, TIMEOUT, RawClient, free_udp_port, run, start_server
from test_reliability import ReconnectingServer, capture_header, chunk_v2, frames, parse_v2

import random

pytestmark = pytest.mark.skipif(not os.path.exists(CLI), reason="bin/axis-mocap not built")

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DAMAGE = re.compile(r"(\d+) damaged chunk\(s\) \((\d+) bytes\) skipped")
CUT = re.compile(r"(\d+) incomplete frame\(s\) \((\d+) bytes\) dropped at connection boundaries")
PACED = re.compile(r"paced over (\d+\.\d+) s")


def frame_lines(res):
    """The decoded frames of a `decode` or `replay --json` run, as their JSON lines."""
    return res.stdout.decode().splitlines()


class UdpRecorder:
    """`record --udp PORT` in the background, until it has `frames` frames (or TIMEOUT s)."""

    def __init__(self, path, frames):
        self.port = free_udp_port()
        self.path = path
        self.proc = subprocess.Popen([CLI, "record", "--udp", str(self.port), "-o", path, "--frames", str(frames),
                                      "--duration", str(TIMEOUT)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        line = self.proc.stderr.readline().decode()
        assert "record: connected" in line, line

    def wait(self):
        _, err = self.proc.communicate(timeout=TIMEOUT + 10)
        assert self.proc.returncode == 0, err.decode()
        return err.decode()


def record_tcp(port, path):
    rec = run("record", "127.0.0.1:%d" % port, "-o", path)
    assert rec.returncode == 0, rec.stderr.decode()


def play_everywhere(capture, tmp_path):
    """{path name: (frame lines, the player's stderr, its exit status)} for every consumer."""
    out = {}
    res = run("decode", capture)
    out["decode"] = (frame_lines(res), res.stderr.decode(), res.returncode)
    expected_frames = len(out["decode"][0])  # when the UDP recorder stops
    res = run("replay", capture, "--fast", "--json")
    out["replay --json"] = (frame_lines(res), res.stderr.decode(), res.returncode)

    raw = str(tmp_path / "raw.bin")
    res = run("replay", capture, "--fast", "--raw", raw, "--force")
    out["replay --raw"] = (frame_lines(run("decode", raw)), res.stderr.decode(), res.returncode)

    for name, args in (("replay --tcp", ["replay", capture, "--fast", "--tcp", "0"]),
                       ("serve --capture --tcp", ["serve", "--capture", capture, "--once", "--tcp", "0",
                                                  "--wait-clients", "1"])):
        server, port = start_server(*args)
        again = str(tmp_path / "again.axcap")
        record_tcp(port, again)
        err = server.communicate(timeout=TIMEOUT)[1].decode()
        out[name] = (frame_lines(run("decode", again)), err, server.returncode)
        os.remove(again)

    for name, args in (("replay --udp", ["replay", capture, "--fast", "--udp"]),
                       ("serve --capture --udp", ["serve", "--capture", capture, "--once", "--udp"])):
        again = str(tmp_path / "again.axcap")
        rec = UdpRecorder(again, expected_frames)
        res = run(*args[:-1], args[-1], "127.0.0.1:%d" % rec.port)
        rec.wait()
        out[name] = (frame_lines(run("decode", again)), res.stderr.decode(), res.returncode)
        os.remove(again)
    return out


def counts(pattern, text):
    m = pattern.search(text)
    return (int(m.group(1)), int(m.group(2))) if m else (0, 0)


def check_every_path_agrees(played, reference, status):
    for name, (lines, err, rc) in played.items():
        print("%s: %d frames, exit %d: %s" % (name, len(lines), rc, (err.strip().splitlines() or [""])[-1]))
    damage = {name: counts(DAMAGE, err) for name, (_, err, _) in played.items()}
    cut = {name: counts(CUT, err) for name, (_, err, _) in played.items()}
    for name, (lines, err, rc) in played.items():
        assert lines == reference, name
        assert rc == status, (name, err)
        assert damage[name] == damage["decode"], (name, damage)
        assert cut[name] == cut["decode"], (name, cut)
    return damage["decode"], cut["decode"]


def damaged_copy(capture, tmp_path, nth_data_chunk):
    """The capture with one byte flipped in the payload of its nth data chunk."""
    data = bytearray(open(capture, "rb").read())
    at, _, size = [c for c in parse_v2(bytes(data)) if c[1] == 0][nth_data_chunk]
    data[at + 32 + size // 2] ^= 0x55
    path = tmp_path / "damaged.axcap"
    path.write_bytes(bytes(data))
    return str(path)


@pytest.fixture
def reconnect_capture(tmp_path):
    """3 frames and half a fourth, a reconnect, then 5 frames: recorded by `record`."""
    server = ReconnectingServer()
    out = str(tmp_path / "reconnect.axcap")
    res = run("record", "127.0.0.1:%d" % server.port, "-o", out, "--keep-going", "--frames", "8")
    assert res.returncode == 0, res.stderr.decode()
    assert [c[1] for c in parse_v2(open(out, "rb").read())].count(1) == 2  # a boundary at each connect
    return out


def test_a_reconnect_with_a_half_frame_plays_the_same_through_every_consumer(reconnect_capture, tmp_path):
    played = play_everywhere(reconnect_capture, tmp_path)
    reference = played["decode"][0]
    assert [int(re.search(r'"frame_index":(\d+)', l).group(1)) for l in reference] == [0, 1, 2, 100, 101, 102,
                                                                                       103, 104]
    damage, cut = check_every_path_agrees(played, reference, 0)
    assert damage == (0, 0)
    assert cut == (1, 400)  # the half frame at the disconnect, on every path

    # A damaged copy: the chunk of the second connection loses its frames, the same everywhere.
    damaged = damaged_copy(reconnect_capture, tmp_path, -1)
    played = play_everywhere(damaged, tmp_path)
    damage, _ = check_every_path_agrees(played, played["decode"][0], 3)
    assert damage[0] == 1
    assert len(played["decode"][0]) < 8


class InterleavedUdpSenders:
    """Three UDP senders (three sockets, three ports), each sending its own avatar's frames split
    over two datagrams; the halves of the three senders interleave on the wire."""

    def __init__(self, port, count=30):
        rng = random.Random(22)
        self.socks = [socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for _ in range(3)]
        for s in self.socks:
            s.bind(("127.0.0.1", 0))
        for i in range(count):
            halves = []
            for a, s in enumerate(self.socks):
                frame = bvh_frame(random_values(rng, 180), 0, 0, a, "sender%d" % a, i)
                halves.append((s, frame[:700], frame[700:]))
            for s, first, _ in halves:
                s.sendto(first, ("127.0.0.1", port))
            for s, _, second in halves:
                s.sendto(second, ("127.0.0.1", port))
            time.sleep(0.005)
        for s in self.socks:
            s.close()


@pytest.fixture
def udp_capture(tmp_path):
    out = str(tmp_path / "senders.axcap")
    rec = UdpRecorder(out, 90)
    InterleavedUdpSenders(rec.port)
    err = rec.wait()
    assert "record: 90 frames" in err, err
    return out


def test_a_udp_capture_of_three_senders_arrives_whole_through_every_consumer(udp_capture, tmp_path):
    chunks = parse_v2(open(udp_capture, "rb").read())
    assert len({open(udp_capture, "rb").read()[at + 20:at + 22] for at, kind, _ in chunks if kind == 0}) == 3
    played = play_everywhere(udp_capture, tmp_path)
    reference = played["decode"][0]
    assert len(reference) == 90
    assert len({re.search(r'"avatar_name":"([^"]*)"', l).group(1) for l in reference}) == 3
    damage, cut = check_every_path_agrees(played, reference, 0)
    assert damage == (0, 0) and cut == (0, 0)

    # A damaged datagram costs its frame (and no other sender's), on every path alike.
    damaged = damaged_copy(udp_capture, tmp_path, 30)
    played = play_everywhere(damaged, tmp_path)
    damage, _ = check_every_path_agrees(played, played["decode"][0], 3)
    assert damage[0] == 1
    assert 88 <= len(played["decode"][0]) <= 89


def timed_capture(tmp_path):
    """21 frames, one every 100 ms: the capture lasts 2 s."""
    data = capture_header() + b"".join(chunk_v2(f, t=i * 100_000_000) for i, f in enumerate(frames(21)))
    path = tmp_path / "timed.axcap"
    path.write_bytes(data)
    return str(path), b"".join(frames(21))


def replay_tcp(path, *timing):
    t0 = time.monotonic()
    server, port = start_server("replay", path, "--tcp", "0", *timing)
    client = RawClient(port)
    err = server.communicate(timeout=TIMEOUT)[1].decode()
    client.join(timeout=TIMEOUT)
    assert server.returncode == 0, err
    return bytes(client.data), err, time.monotonic() - t0


def replay_udp(path, *timing):
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.settimeout(0.1)  # only to look at `done` now and then
    got = bytearray()
    done = threading.Event()

    def receive():
        while not done.is_set():
            try:
                got.extend(sock.recv(65536))
            except socket.timeout:
                pass

    reader = threading.Thread(target=receive, daemon=True)
    reader.start()
    t0 = time.monotonic()
    res = run("replay", path, "--udp", "127.0.0.1:%d" % sock.getsockname()[1], *timing)
    elapsed = time.monotonic() - t0
    time.sleep(0.2)  # the last datagrams, already sent, reach the socket
    done.set()
    reader.join(timeout=TIMEOUT)
    sock.close()
    assert res.returncode == 0, res.stderr.decode()
    return bytes(got), res.stderr.decode(), elapsed


@pytest.mark.parametrize("replay", [replay_tcp, replay_udp], ids=["tcp", "udp"])
def test_fast_and_speed_pace_network_replays(tmp_path, replay):
    path, stream = timed_capture(tmp_path)
    runs = {}
    for name, timing in (("original", ()), ("speed 4", ("--speed", "4")), ("fast", ("--fast",))):
        data, err, elapsed = replay(path, *timing)
        assert data == stream, name  # every frame, whatever the pace
        paced = float(PACED.search(err).group(1))
        print("%s %s: paced over %.3f s, took %.2f s" % (replay.__name__, name, paced, elapsed))
        runs[name] = (paced, elapsed)
    # The sender's own schedule: the capture's 2 s, a quarter of it, none.
    assert runs["original"][0] == pytest.approx(2.0, abs=1e-3)
    assert runs["speed 4"][0] == pytest.approx(0.5, abs=1e-3)
    assert runs["fast"][0] == 0
    # Only lower bounds on the clock (a schedule cannot be beaten), and the order of the extremes.
    assert runs["original"][1] >= 2.0
    assert runs["speed 4"][1] >= 0.5
    assert runs["fast"][1] < runs["original"][1]


GODOT = shutil.which(os.environ.get("GODOT", "godot"))
GODOT_LIB = os.path.join(ROOT, "addons", "axis_mocap", "bin", "libaxis_mocap.linux.template_debug.x86_64.so")


def godot_plays(capture, tmp_path):
    """What an AxisMocapReceiver in a headless Godot saw of `capture` (tests/godot/project/capture_probe.gd)."""
    out = tmp_path / "godot.json"
    res = subprocess.run([GODOT, "--headless", "--path", os.path.join(ROOT, "tests", "godot", "project"), "-s",
                          "res://capture_probe.gd", "--", os.path.abspath(capture), str(out)],
                         capture_output=True, timeout=TIMEOUT + 60)
    assert res.returncode == 0 and out.exists(), res.stdout.decode()[-2000:] + res.stderr.decode()[-2000:]
    return json.loads(out.read_text())


def decoded_avatars(lines):
    """{avatar index: (frames, last frame index, last Hips position in metres)} from decode's JSON lines."""
    out = {}
    for line in lines:
        f = json.loads(line)
        count = out.get(f["avatar_index"], (0,))[0]
        out[f["avatar_index"]] = (count + 1, f["frame_index"], [v / 100.0 for v in f["values"][:3]])
    return out


@pytest.mark.skipif(GODOT is None or not os.path.exists(GODOT_LIB),
                    reason="needs Godot (GODOT or godot on PATH) and the built GDExtension (scons godot target=template_debug)")
@pytest.mark.parametrize("fixture", ["reconnect_capture", "udp_capture"])
def test_the_godot_receiver_plays_a_capture_as_decode_reads_it(fixture, request, tmp_path):
    """AxisMocapReceiver.simulator_file plays a capture through the same capture source: the same
    frames per avatar (count, last index, last pose), and a disconnected reason that names the
    same damage and cut frames as decode's summary, clean and damaged."""
    install = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "install_addon.py")], capture_output=True)
    assert install.returncode == 0, install.stderr.decode()
    capture = request.getfixturevalue(fixture)
    for path in (capture, damaged_copy(capture, tmp_path, -1 if fixture == "reconnect_capture" else 30)):
        res = run("decode", path)
        lines = frame_lines(res)
        want = decoded_avatars(lines)
        seen = godot_plays(path, tmp_path)
        print(fixture, os.path.basename(path), seen["reason"])
        assert seen["frames"] == len(lines)
        assert seen["pose_decodes"] == len(lines)  # every BVH frame posed once
        got = {a["index"]: a for a in seen["avatars"]}
        assert sorted(got) == sorted(want)
        for index, (count, last, hips) in want.items():
            assert got[index]["bvh_frames"] == count, index
            assert got[index]["last_frame_index"] == last, index
            assert got[index]["hips_m"] == pytest.approx(hips, abs=1e-6), index
        assert seen["reason"].startswith("simulator source ended")
        err = res.stderr.decode()
        assert counts(DAMAGE, seen["reason"]) == counts(DAMAGE, err)
        assert counts(CUT, seen["reason"]) == counts(CUT, err)
