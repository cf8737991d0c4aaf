"""`axis-mocap bvh` keeps every decoded frame (issue 20): one BVH frame per frame that `decode`
prints, ordered by frame_index within a session and never by chunk receive time; gaps filled up
to a bound; a session reset or a jump past the bound is a reported break; non-finite values are
held. The bytes are built here with struct (test_decode / test_reliability helpers), independently
of the C++ encoders."""
import json
import math
import os
import re
import signal
import struct
import subprocess
import time

import pytest

from test_decode import bvh_frame, f32
from test_net_cli import start_server
from test_reliability import capture_header, chunk_v2, parse_v2

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("AXIS_MOCAP_CLI") or os.path.join(ROOT, "bin", "axis-mocap")
pytestmark = pytest.mark.skipif(not os.path.exists(CLI), reason="bin/axis-mocap not built")


def max_filled_frames():
    """The fill bound, read from its one home (src/core/record/frame_sequence.h)."""
    text = open(os.path.join(ROOT, "src", "core", "record", "frame_sequence.h")).read()
    return int(re.search(r"kMaxFilledFrames = (\d+)", text).group(1))


def run(*args, check=True):
    res = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=120)
    if check:
        assert res.returncode == 0, res.stderr
    return res


def run_measured(args, tmp_path):
    """(returncode, stderr, peak RSS in MiB) of one CLI run: GNU time's figure when /usr/bin/time is
    there, else the kernel's rusage of the child (which counts the forked Python before exec)."""
    err_path = tmp_path / "stderr.txt"
    gnu_time = os.path.exists("/usr/bin/time")
    cmd = (["/usr/bin/time", "-f", "peak_kib=%M"] if gnu_time else []) + [CLI, *args]
    with open(err_path, "wb") as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(proc.pid, 0)
    text = err_path.read_text()
    peak_kib = usage.ru_maxrss
    if gnu_time:
        m = re.search(r"^peak_kib=(\d+)$", text, re.M)
        assert m, text
        peak_kib = int(m.group(1))
        text = text[:m.start()]
    return os.waitstatus_to_exitcode(status), text, peak_kib / 1024.0


def yaw_frame(i, frame_index, avatar=0, yaw=None):
    """A frame whose Hips yaw is `i` degrees (or `yaw`), no displacement."""
    values = [0.0] * 180
    values[1] = 91.43
    values[3] = float(i) if yaw is None else yaw
    values[4] = 0.25 * (i % 7)  # pitch: every frame distinct in two channels
    return bvh_frame(values, with_disp=0, with_ref=0, avatar_index=avatar, frame_index=frame_index)


def string_frame(values, avatar=0, name="chr00"):
    return ("%d %s " % (avatar, name) + " ".join("%.9g" % v for v in values) + " ||\r\n").encode()


def capture_of(chunks):
    """chunks: [(time_ns, payload)] or [(time_ns, None)] for a connection boundary."""
    out = capture_header()
    for t, payload in chunks:
        out += chunk_v2(b"", t=t, kind=1) if payload is None else chunk_v2(payload, t=t)
    return out


def in_chunks(frames, per_chunk, rate):
    """Frames grouped `per_chunk` to a chunk, each chunk stamped with its last frame's time."""
    chunks = []
    for start in range(0, len(frames), per_chunk):
        group = frames[start:start + per_chunk]
        chunks.append((int((start + len(group)) / rate * 1e9), b"".join(group)))
    return chunks


def export(tmp_path, src_bytes, *args, name="in.axcap"):
    src = tmp_path / name
    src.write_bytes(src_bytes)
    out = tmp_path / (name + ".bvh")
    res = run("bvh", str(src), "-o", str(out), *args, check=False)
    return res, out


def motion(path):
    """(frame count, frame time, rows as lists of floats) of a BVH file, read plainly."""
    lines = open(path).read().splitlines()
    at = lines.index("MOTION")
    count = int(lines[at + 1].split(":")[1])
    frame_time = float(lines[at + 2].split(":")[1])
    rows = [[float(v) for v in line.split()] for line in lines[at + 3:] if line.strip()]
    assert len(rows) == count
    return count, frame_time, rows


def hips_yaw(rows):
    return [r[3] for r in rows]  # Hips: Xposition Yposition Zposition Yrotation Xrotation Zrotation


def decoded(path, avatar=0):
    out = run("decode", str(path)).stdout
    return [f for f in map(json.loads, out.splitlines())
            if f["kind"] in ("bvh", "bvh_string") and f["avatar_index"] == avatar]


# --- defect 1: frames of one chunk share its receive time ----------------------------------------

def test_four_frames_per_chunk_keep_every_pose(tmp_path):
    frames = [yaw_frame(i, 500 + i) for i in range(200)]
    res, out = export(tmp_path, capture_of(in_chunks(frames, 4, 60.0)))
    assert res.returncode == 0, res.stderr
    count, frame_time, rows = motion(out)
    print("4 frames per chunk: %d BVH frames, %d distinct poses, frame time %.6f; %s"
          % (count, len(set(map(tuple, rows))), frame_time, res.stderr.strip()))
    assert count == 200 and len(set(map(tuple, rows))) == 200
    assert hips_yaw(rows) == pytest.approx([float(i) for i in range(200)], abs=1e-3)
    assert "0 missing filled" in res.stderr
    assert frame_time == pytest.approx(1 / 60.0, rel=0.02)


def test_one_chunk_of_100_frames_gives_100_frames_like_the_raw_bytes(tmp_path):
    frames = [yaw_frame(i, i) for i in range(100)]
    res, out = export(tmp_path, capture_of([(0, b"".join(frames))]), "--rate", "90")
    assert res.returncode == 0, res.stderr
    raw_res, raw_out = export(tmp_path, b"".join(frames), "--rate", "90", name="in.raw")
    assert raw_res.returncode == 0, raw_res.stderr
    count, frame_time, rows = motion(out)
    print("one chunk of 100 frames: %d BVH frames; %s" % (count, res.stderr.strip()))
    assert count == 100 and motion(raw_out) == (count, frame_time, rows)
    assert frame_time == pytest.approx(1 / 90.0)


def test_string_frames_in_a_capture_keep_every_frame_and_the_frame_time(tmp_path):
    rate = 120.0
    frames = []
    for i in range(200):
        values = [0.0] * 180
        values[1], values[3] = 91.43, float(i)
        frames.append(string_frame(values))
    res, out = export(tmp_path, capture_of(in_chunks(frames, 4, rate)))
    assert res.returncode == 0, res.stderr
    count, frame_time, rows = motion(out)
    print("string frames, 4 per chunk: %d BVH frames, frame time %.6f (1/%.1f); %s"
          % (count, frame_time, 1 / frame_time, res.stderr.strip()))
    assert count == 200
    assert hips_yaw(rows) == pytest.approx([float(i) for i in range(200)], abs=1e-3)
    assert frame_time == pytest.approx(1 / rate, rel=0.02)


@pytest.fixture(scope="module")
def paused_capture(tmp_path_factory):
    """A real `record` of `serve` over loopback TCP, paused 5 times for 250 ms (SIGSTOP), so the
    stream arrives in bursts of many frames per read."""
    path = str(tmp_path_factory.mktemp("paused") / "paused.axcap")
    server, port = start_server("serve", "--tcp", "0", "--rate", "120", "--duration", "60")
    try:
        rec = subprocess.Popen([CLI, "record", "127.0.0.1:%d" % port, "-o", path, "--frames", "600"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        time.sleep(0.5)
        for _ in range(5):
            rec.send_signal(signal.SIGSTOP)
            time.sleep(0.25)
            rec.send_signal(signal.SIGCONT)
            time.sleep(0.3)
        _, err = rec.communicate(timeout=60)
        assert rec.returncode == 0, err.decode()
    finally:
        server.kill()
        server.wait()
    return path


def test_a_paused_live_capture_its_raw_dump_and_its_string_frames_give_what_decode_prints(paused_capture,
                                                                                            tmp_path):
    stream = decoded(paused_capture)
    data = open(paused_capture, "rb").read()
    chunks = parse_v2(data)
    sizes = [size for _, kind, size in chunks if kind == 0]
    per_chunk = len(stream) / max(1, len(sizes))
    # The raw dump: the chunk payloads back to back. The string frames: each decoded frame's values
    # as text, in the capture's own chunks' times.
    raw = b"".join(data[at + 32:at + 32 + size] for at, kind, size in chunks if kind == 0)
    times = [struct.unpack_from("<q", data, at + 8)[0] for at, kind, size in chunks if kind == 0]
    text_chunks, done, total = [], 0, 0
    for size, t in zip(sizes, times):
        total += size
        complete = total // 1480  # the frames finished by this chunk (the simulator's are 1480 bytes)
        text_chunks.append((t, b"".join(string_frame(f["values"]) for f in stream[done:complete])))
        done = complete
    results = {}
    for name, src_bytes, args in (("capture", data, ()), ("raw", raw, ("--rate", "120")),
                                  ("string", capture_of(text_chunks), ())):
        res, out = export(tmp_path, src_bytes, *args, name=name)
        assert res.returncode == 0, res.stderr
        results[name] = motion(out)
        print("%s: %d BVH frames, frame time %.6f; %s" % (name, results[name][0], results[name][1],
                                                          res.stderr.strip()))
    print("paused capture: %d frames decoded in %d chunks (%.1f frames per chunk)"
          % (len(stream), len(sizes), per_chunk))
    assert per_chunk > 1.05  # the pauses made multi-frame reads
    for name, (count, frame_time, rows) in results.items():
        assert count == len(stream), name
        assert frame_time == pytest.approx(1 / 120.0, rel=0.05), name
    assert results["raw"][2] == results["capture"][2]  # the same poses, value for value
    assert results["string"][2] == results["capture"][2]
    # ...and they are the stream's: Hips position and rotation of every frame.
    rows = results["capture"][2]
    for frame, row in zip(stream, rows):
        assert row[:3] == pytest.approx(frame["values"][:3], abs=1e-3)


# --- defect 2: a frame_index jump is not filled without a bound -----------------------------------

@pytest.mark.parametrize("jump", [2 ** 20, 2 ** 31 - 1])
def test_a_huge_frame_index_jump_is_a_break_in_bounded_memory(tmp_path, jump):
    frames = [yaw_frame(0, 0), yaw_frame(1, 1), yaw_frame(2, jump), yaw_frame(3, jump + 1)]
    src = tmp_path / "jump.raw"
    src.write_bytes(b"".join(frames))
    out = tmp_path / "jump.bvh"
    rc, err, peak_mib = run_measured(["bvh", str(src), "-o", str(out)], tmp_path)
    _, _, baseline_mib = run_measured(["--version"], tmp_path)
    print("frame_index 1 -> %d: exit %d, peak RSS %.1f MiB (axis-mocap --version: %.1f MiB), %d bytes "
          "written; %s" % (jump, rc, peak_mib, baseline_mib, out.stat().st_size if out.exists() else 0,
                           err.strip()))
    assert rc == 0, err
    count, _, rows = motion(out)
    assert count == 4 and hips_yaw(rows) == pytest.approx([0, 1, 2, 3], abs=1e-3)
    assert "2 segments" in err and "frame_index 1 -> %d" % jump in err
    assert peak_mib < baseline_mib + 16


def test_gaps_up_to_the_bound_are_filled_and_one_past_it_is_a_break(tmp_path):
    bound = max_filled_frames()
    frames = [yaw_frame(0, 0), yaw_frame(1, 1 + bound), yaw_frame(2, 2 + 2 * bound + 1)]
    res, out = export(tmp_path, b"".join(frames), name="bound.raw")
    assert res.returncode == 0, res.stderr
    count, _, rows = motion(out)
    print("gaps of %d and %d missing frames: %d BVH frames; %s" % (bound, bound + 1, count, res.stderr.strip()))
    assert count == 2 + bound + 1
    assert "%d missing filled" % bound in res.stderr and "2 segments" in res.stderr
    assert hips_yaw(rows) == pytest.approx([0.0] * (bound + 1) + [1.0, 2.0], abs=1e-3)


# --- defect 5: a frame_index reset starts a new segment, nothing is dropped -----------------------

@pytest.mark.parametrize("with_boundary", [True, False])
def test_a_frame_index_reset_keeps_both_sessions(tmp_path, with_boundary):
    first = [yaw_frame(i, 1000 + i) for i in range(100)]
    second = [yaw_frame(100 + i, i) for i in range(200)]
    chunks = in_chunks(first, 2, 60.0)
    if with_boundary:
        chunks.append((chunks[-1][0] + 1, None))  # a reconnect, as `record --keep-going` marks it
    chunks += [(t + int(5e9), p) for t, p in in_chunks(second, 2, 60.0)]
    res, out = export(tmp_path, capture_of(chunks))
    assert res.returncode == 0, res.stderr
    count, frame_time, rows = motion(out)
    print("1000..1099 then 0..199 (boundary: %s): %d BVH frames; %s" % (with_boundary, count, res.stderr.strip()))
    assert count == 300
    assert hips_yaw(rows) == pytest.approx([float(i) for i in range(300)], abs=1e-3)
    assert "2 segments" in res.stderr and "frame_index 1099 -> 0 at frame 100" in res.stderr
    assert frame_time == pytest.approx(1 / 60.0, rel=0.02)


# --- defect 6: a non-finite value is held, not spread ----------------------------------------------

def test_a_nan_frame_is_held_and_does_not_spoil_later_frames(tmp_path):
    frames = [yaw_frame(i, i, yaw=(math.nan if i == 10 else float(i))) for i in range(40)]
    frames[20] = yaw_frame(20, 20, yaw=math.inf)
    res, out = export(tmp_path, b"".join(frames), "--rate", "60", name="nan.raw")
    assert res.returncode == 0, res.stderr
    text = open(out).read()
    count, _, rows = motion(out)
    print("NaN at frame 10, inf at 20: %s" % res.stderr.strip())
    assert "nan" not in text.lower() and "inf" not in text.lower()
    assert count == 40
    expected = [float(i) for i in range(40)]
    expected[10], expected[20] = 9.0, 19.0  # the last finite pose of that joint
    assert hips_yaw(rows) == pytest.approx(expected, abs=1e-3)
    assert [r[4] for r in rows][11] == pytest.approx(0.25 * (11 % 7), abs=1e-3)
    assert "non-finite values held (2 frames)" in res.stderr


def test_a_repeated_frame_index_is_reported(tmp_path):
    frames = [yaw_frame(i, i) for i in range(10)]
    frames.insert(5, yaw_frame(99, 4))
    res, out = export(tmp_path, b"".join(frames), name="repeat.raw")
    assert res.returncode == 0, res.stderr
    count, _, rows = motion(out)
    assert count == 10 and hips_yaw(rows) == pytest.approx([float(i) for i in range(10)], abs=1e-3)
    assert "1 repeated frame_index skipped" in res.stderr


# --- memory does not grow with the take (issue 25 asks the same of the recorder's export) ----------

def test_bvh_memory_does_not_grow_with_the_number_of_frames(tmp_path):
    peaks = {}
    for n in (200, 20000):
        values = [0.0] * 354
        values[1] = 91.43
        frames = []
        for i in range(n):
            values[3] = float(i % 360)
            frames.append(bvh_frame(values, with_disp=1, with_ref=0, frame_index=i))
        src = tmp_path / ("long%d.raw" % n)
        src.write_bytes(b"".join(frames))
        rc, err, peaks[n] = run_measured(["bvh", str(src), "-o", str(tmp_path / ("long%d.bvh" % n))], tmp_path)
        assert rc == 0, err
        assert "%d frames (0 missing filled)" % n in err
    print("bvh peak RSS: %.1f MiB for 200 frames, %.1f MiB for 20000 frames (%.0f MB of input)"
          % (peaks[200], peaks[20000], 20000 * 1480 / 1e6))
    assert peaks[20000] < peaks[200] + 8
