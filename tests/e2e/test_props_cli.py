"""`decode` prints generation C rigid bodies and grounding (protocol.md §2.4.1): frames built
here byte by byte from the documented layout, and `serve --prop` (a stick in the right hand)."""
import json
import os
import socket
import struct
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("AXIS_MOCAP_CLI") or os.path.join(ROOT, "bin", "axis-mocap")
TIMEOUT = 60

pytestmark = pytest.mark.skipif(not os.path.exists(CLI), reason="bin/axis-mocap not built")


def gen_c_frame(frame_index, rigid_on_wire, rigid, grounded=None):
    """A 2.1.0.4 frame, 354 floats, then the sections; `rigid` is a list of (id, bone, pos, xyzw)."""
    flags = 0x40000000 if grounded is not None else 0
    header = struct.pack("<H4sHBBI32sIIII H", 0xDDFF, bytes([4, 0, 1, 2]), 354, 1, 0, 0,
                         b"prop".ljust(32, b"\0"), frame_index, 1, 0, flags, 0xEEFF)
    assert len(header) == 64
    body = struct.pack("<354f", *([0.0] * 354))
    tail = struct.pack("<I", rigid_on_wire)
    for rid, bone, pos, rot in rigid:
        tail += struct.pack("<iIIi3f4f", rid, 0, bone, 0, *pos, *rot)
    if grounded is not None:
        tail += struct.pack("<I", 0) + struct.pack("<I", len(grounded)) + struct.pack("<%dI" % len(grounded), *grounded)
    return header + body + tail


def test_decode_prints_rigid_bodies_and_grounding_and_survives_a_damaged_count(tmp_path):
    frames = [
        gen_c_frame(1, 1, [(7, 10, (1.5, 2.0, -3.0), (0.0, 0.6, 0.0, 0.8))], grounded=[3, 6]),
        gen_c_frame(2, 3, [(7, 10, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))], grounded=None),  # says 3, has 1
        gen_c_frame(3, 2, [(7, 0xFFFFFFFF, (4.0, 5.0, 6.0), (0, 0, 0, 1)), (8, 14, (0, 0, 0), (0, 0, 0, 1))],
                    grounded=[]),
    ]
    path = tmp_path / "gen_c.bin"
    path.write_bytes(b"".join(frames))
    res = subprocess.run([CLI, "decode", str(path)], capture_output=True, timeout=TIMEOUT)
    assert res.returncode == 0, res.stderr.decode()
    out = [json.loads(l) for l in res.stdout.decode().splitlines()]
    assert [f["frame_index"] for f in out] == [1, 2, 3]
    first = out[0]["rigid_bodies"][0]
    assert first["id"] == 7 and first["joint"] == "RightHand" and first["position"] == [1.5, 2, -3]
    assert first["rotation_xyzw"] == pytest.approx([0, 0.6, 0, 0.8])
    assert out[0]["grounding"]["grounded_joints"] == ["RightFoot", "LeftFoot"]
    assert out[1].get("sections_damaged") is True
    assert [b["id"] for b in out[2]["rigid_bodies"]] == [7, 8]
    assert out[2]["rigid_bodies"][0]["joint"] is None and out[2]["rigid_bodies"][1]["joint"] == "LeftHand"
    assert out[2]["grounding"]["grounded"] == []


def test_serve_prop_sends_a_moving_stick_in_the_right_hand(tmp_path):
    proc = subprocess.Popen([CLI, "serve", "--tcp", "0", "--prop", "--frames", "30", "--wait-clients", "1",
                             "--rate", "240"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    line = proc.stdout.readline().decode()
    assert line.startswith("serving tcp "), line
    sock = socket.create_connection(("127.0.0.1", int(line.rsplit(":", 1)[1])), timeout=TIMEOUT)
    data = bytearray()
    while True:
        chunk = sock.recv(65536)
        if not chunk:
            break
        data += chunk
    sock.close()
    proc.wait(timeout=TIMEOUT)
    live = tmp_path / "live.bin"
    live.write_bytes(bytes(data))
    res = subprocess.run([CLI, "decode", str(live)], capture_output=True, timeout=TIMEOUT)
    assert res.returncode == 0
    out = [json.loads(l) for l in res.stdout.decode().splitlines()]
    assert len(out) == 30
    assert all(f["version"] == "2.1.0.4" for f in out)
    sticks = [f["rigid_bodies"][0] for f in out]
    assert all(s["id"] == 1 and s["joint"] == "RightHand" for s in sticks)
    assert sticks[0]["position"] != sticks[-1]["position"], "the prop moves with the hand"
    assert all(set(f["grounding"]["grounded_joints"]) <= {"RightFoot", "LeftFoot"} for f in out)
