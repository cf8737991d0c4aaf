"""End-to-end tests of `axis-mocap bvh`: a simulator capture recorded by the CLI, exported as BVH,
then opened with an independent BVH parser from PyPI (`bvh`) and compared with the stream values
that `axis-mocap decode` reports."""
import json
import math
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("AXIS_MOCAP_CLI") or os.path.join(ROOT, "bin", "axis-mocap")

bvh = pytest.importorskip("bvh", reason="the PyPI package `bvh` is not installed (pip install bvh)")


def run(*args, check=True):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=60, check=check)


def quat(axis, degrees):
    h = math.radians(degrees) / 2
    s = math.sin(h)
    return (math.cos(h), s if axis == "X" else 0.0, s if axis == "Y" else 0.0, s if axis == "Z" else 0.0)


def mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def euler_quat(order, angles):
    """BVH convention: the channels in file order, each rotating about its own (intrinsic) axis."""
    q = (1.0, 0.0, 0.0, 0.0)
    for axis, a in zip(order, angles):
        q = mul(q, quat(axis, a))
    return q


def angle_between(a, b):
    d = min(1.0, abs(sum(x * y for x, y in zip(a, b))))
    return math.degrees(2 * math.acos(d))


def decoded_frames(path, avatar):
    out = run("decode", path).stdout
    frames = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    return [f for f in frames if f.get("kind") == "bvh" and f["avatar_index"] == avatar]


@pytest.fixture(scope="module")
def capture(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("bvh") / "take.axcap")
    run("record", "--sim", "--rate", "120", "--avatars", "2", "-o", path, "--frames", "240")
    return path


def test_bvh_export_opens_in_pypi_parser_and_matches_the_stream(capture, tmp_path):
    out = str(tmp_path / "take.bvh")
    result = run("bvh", capture, "-o", out, "--avatar", "1")
    assert "frames" in result.stderr
    with open(out) as f:
        mocap = bvh.Bvh(f.read())
    stream = decoded_frames(capture, 1)
    assert len(stream) >= 100
    names = mocap.get_joints_names()
    assert len(names) == 59
    assert names[0] == "Hips" and "Neck1" in names and "RightHandPinky3" in names
    assert mocap.nframes == len(stream)
    assert mocap.frame_time == pytest.approx(1 / 120, rel=0.05)
    worst_rotation = worst_position = 0.0
    for i, frame in enumerate(stream):
        values = frame["values"]
        for j, name in enumerate(names):
            channels = mocap.joint_channels(name)
            row = mocap.frame_joint_channels(i, name, channels)
            assert channels[:3] == ["Xposition", "Yposition", "Zposition"]
            order = "".join(c[0] for c in channels[3:])
            assert order == "YXZ"
            for k in range(3):
                worst_position = max(worst_position, abs(row[k] - values[6 * j + k]))
            q_file = euler_quat(order, row[3:])
            q_stream = euler_quat(order, values[6 * j + 3:6 * j + 6])
            worst_rotation = max(worst_rotation, angle_between(q_file, q_stream))
    print("BVH export vs stream: worst rotation %.6f deg, worst position %.6f cm" % (worst_rotation,
                                                                                     worst_position))
    assert worst_rotation < 0.01
    assert worst_position < 1e-3


def test_bvh_export_rejects_bad_input_clearly(capture, tmp_path):
    missing = run("bvh", str(tmp_path / "nope.axcap"), "-o", str(tmp_path / "x.bvh"), check=False)
    assert missing.returncode == 1 and "axis-mocap bvh" in missing.stderr
    no_avatar = run("bvh", capture, "-o", str(tmp_path / "x.bvh"), "--avatar", "9", check=False)
    assert no_avatar.returncode == 1 and "avatar 9" in no_avatar.stderr
    assert not os.path.exists(str(tmp_path / "x.bvh"))
    unwritable = run("bvh", capture, "-o", str(tmp_path / "no" / "dir" / "x.bvh"), check=False)
    assert unwritable.returncode == 1
    assert run("bvh", capture, check=False).returncode == 2  # no -o


def test_bvh_export_holds_the_pose_through_missing_frames(tmp_path):
    """A raw stream (no receive times) with frames 13..15 missing: the file keeps one row per frame
    period at --rate, and the missing rows repeat the frame before the gap."""
    from test_decode import bvh_frame  # the struct-built encoder of the decode tests

    raw = b""
    present = [i for i in range(20) if not 13 <= i <= 15]
    for i in present:
        values = [0.0] * 180
        values[1] = 91.43
        values[3] = float(i)  # Hips yaw = frame index, degrees
        raw += bvh_frame(values, with_disp=0, with_ref=0, frame_index=100 + i)
    src = tmp_path / "gaps.raw"
    src.write_bytes(raw)
    out = str(tmp_path / "gaps.bvh")
    result = run("bvh", str(src), "-o", out, "--rate", "90")
    assert "3 missing filled" in result.stderr
    with open(out) as f:
        mocap = bvh.Bvh(f.read())
    assert mocap.nframes == 20
    assert mocap.frame_time == pytest.approx(1 / 90)
    yaw = [mocap.frame_joint_channel(i, "Hips", "Yrotation") for i in range(20)]
    expected = [float(i) if i in present else 12.0 for i in range(20)]
    assert yaw == pytest.approx(expected, abs=1e-3)
