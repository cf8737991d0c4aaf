"""The Windows CLI (axis-mocap.exe, mingw-w64) really run, under Wine, on loopback.

- `decode` of byte-exact test vectors (the Python-built frames of tests/e2e/test_decode.py, and
  captures of every `serve --kind` recorded by the Linux CLI) prints the same bytes as Linux's;
- `axis-mocap.exe serve` -> `axis-mocap.exe record` -> `decode` round trip over TCP;
- a Linux <-> Windows mix: the Windows `serve` feeding the Linux `record`, over TCP and UDP, and
  the Linux `serve` feeding the Windows `record`.

Skipped (with the reason) when Wine or the .exe is missing or Wine cannot start a program here.
    AXIS_MOCAP_EXE   the .exe (default build/windows-x86_64/cli/axis-mocap.exe)
    WINE             the Wine loader (default `wine` on PATH)
"""
import importlib.util
import os
import random
import re
import shutil
import socket
import subprocess
import tempfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LINUX = os.environ.get("AXIS_MOCAP_CLI") or os.path.join(ROOT, "bin", "axis-mocap")
EXE = os.environ.get("AXIS_MOCAP_EXE") or os.path.join(ROOT, "build", "windows-x86_64", "cli", "axis-mocap.exe")
WINE = shutil.which(os.environ.get("WINE", "wine"))
TIMEOUT = 120  # a bound, not a timed assert

_spec = importlib.util.spec_from_file_location("e2e_decode", os.path.join(ROOT, "tests", "e2e", "test_decode.py"))
vectors = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(vectors)


def wine_env():
    env = dict(os.environ)
    env.setdefault("WINEPREFIX", os.path.join(ROOT, "build", "wine-prefix"))
    env.setdefault("WINEDEBUG", "-all")
    env.pop("DISPLAY", None)  # no window, no X needed
    return env


def windows(*args):
    return [WINE, EXE, *args]


def linux(*args):
    return [LINUX, *args]


@pytest.fixture(scope="session", autouse=True)
def wine_runs():
    if not os.path.isfile(LINUX):
        pytest.skip("the Linux CLI is not built (%s)" % LINUX)
    if not os.path.isfile(EXE):
        pytest.skip("axis-mocap.exe is not built (scons core_platform=windows cli)")
    if WINE is None:
        pytest.skip("Wine is not installed (apt-get install wine wine64)")
    # One wineserver for the whole session. The first Wine program also starts Wine's services
    # (winedevice.exe, ...), which inherit its stdout and stderr and outlive it: give that first
    # program files, not pipes, or every later capture_output waits for the services to exit.
    wineserver = shutil.which("wineserver")
    if wineserver:
        subprocess.run([wineserver, "-p"], env=wine_env(), timeout=TIMEOUT,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with tempfile.TemporaryFile() as out:
        try:
            rc = subprocess.run(windows("help"), stdin=subprocess.DEVNULL, stdout=out, stderr=out, timeout=300,
                                env=wine_env()).returncode
        except subprocess.TimeoutExpired:
            pytest.skip("Wine did not start axis-mocap.exe within 300 s")
        out.seek(0)
        said = out.read()
    if rc != 0 or b"usage: axis-mocap" not in said:
        pytest.skip("Wine cannot run axis-mocap.exe here (exit %d): %s" % (rc, said.decode(errors="replace")[-300:]))
    yield
    if wineserver:
        subprocess.run([wineserver, "-k"], env=wine_env(), timeout=TIMEOUT)


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, timeout=TIMEOUT, env=wine_env(), **kw)


def text(stream):
    """stderr is a text stream: Windows ends its lines with CRLF."""
    return stream.decode(errors="replace").replace("\r\n", "\n")


def start_server(cmd):
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=wine_env())
    line = proc.stdout.readline().decode().strip()
    if not line.startswith("serving tcp "):
        proc.kill()
        pytest.fail("server did not start: %r %s" % (line, proc.stderr.read().decode(errors="replace")))
    return proc, int(line.rsplit(":", 1)[1])


def finish(proc):
    try:
        _, err = proc.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        pytest.fail("server did not finish: " + text(err))
    assert proc.returncode == 0, text(err)


def serve_then_record(server_cmd, recorder_cmd):
    """Runs the server (--wait-clients 1) and a `record` of it to completion; record's result."""
    server, port = start_server(server_cmd)
    rec = run(recorder_cmd("127.0.0.1:%d" % port))
    finish(server)
    assert rec.returncode == 0, text(rec.stderr)
    return rec


def free_udp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def raw_vectors():
    """Frames built independently of the C++ encoders, one per wire layout, in one stream."""
    rng = random.Random(12)
    v = vectors
    out = {}  # layout name -> one frame
    for disp in (0, 1):
        for ref in (0, 1):
            n = 59 * (6 if disp else 3) + (6 if ref else 0) + (3 if not disp else 0)
            out["bvh_d%d_r%d" % (disp, ref)] = v.bvh_frame(v.random_values(rng, n), disp, ref)
    out["bvh_gen_a"] = v.bvh_frame_gen_a(v.random_values(rng, 180), 0, 0, 3, "Neuron", 77)
    part = {"sensor_quat": [0.5, 0.5, 0.5, 0.5], "gyro": [1, 2, 3], "accel": [0, -9.8, 0], "velocity": [0.1, 0, 0],
            "position": [0, 1, 0], "bone_quat": [0, 0, 0, 1], "lost": 1}
    out["calc"] = v.calc_frame([part] * 21, 0xFE)
    bone = {"position": [1, 2, 3], "velocity": [0, 0, 0], "quat": [1, 0, 0, 0], "accel": [0, 0, 0], "gyro": [0, 0, 0]}
    out["calc_legacy"] = v.legacy_calc_frame([bone] * 21, [0.0] * 3)
    garbage = b"garbage" + v.command_pack_old() + b"\x00\xff" * 5 + v.command_pack_new(b"hi")
    # One stream (decode frames it like a live one) and a frame cut short at the end.
    return garbage.join(out[k] for k in sorted(out)) + out["bvh_gen_a"][:40]


def test_decode_matches_linux_byte_for_byte(tmp_path):
    cases = {"raw_vectors": raw_vectors()}
    for kind in ("bvh", "bvh-a", "string", "calc"):  # captures in the capture-file format
        capture = str(tmp_path / ("capture_%s.bin" % kind))
        serve_then_record(linux("serve", "--tcp", "0", "--frames", "20", "--kind", kind, "--avatars", "2",
                                "--wait-clients", "1"), lambda addr: linux("record", addr, "-o", capture))
        with open(capture, "rb") as f:
            cases["capture_" + kind] = f.read()
    for name, data in sorted(cases.items()):
        path = str(tmp_path / (name + ".bin"))
        with open(path, "wb") as f:
            f.write(data)
        want = run(linux("decode", path))
        got = run(windows("decode", path))
        assert want.returncode == 0 and want.stdout, name + ": " + text(want.stderr)
        assert got.returncode == want.returncode, name + ": " + text(got.stderr)
        assert got.stdout == want.stdout, name + ": JSON differs from Linux's"
        assert text(got.stderr) == text(want.stderr), name
    data = cases["capture_bvh"]  # stdin must be read as bytes (no CRLF or ^Z translation)
    assert run(windows("decode", "-"), input=data).stdout == run(linux("decode", "-"), input=data).stdout


def test_csv_and_bvh_files_match_linux(tmp_path):
    # The files a researcher gets from a capture: "\n" line ends on Windows too (not the C runtime's
    # text-mode "\r\n"). The CSV copies the stream's values, so it is the same bytes; the BVH is
    # computed (quaternions to Euler angles), and the two C libraries' sin/atan2 may differ in the
    # last bit, so its numbers agree within a few float steps and everything else is identical.
    for kind, command, ext in (("calc", "csv", "csv"), ("bvh", "bvh", "bvh")):
        capture = str(tmp_path / ("capture_%s.bin" % kind))
        serve_then_record(linux("serve", "--tcp", "0", "--frames", "30", "--kind", kind, "--wait-clients", "1"),
                          lambda addr: linux("record", addr, "-o", capture))
        want, got = str(tmp_path / ("linux." + ext)), str(tmp_path / ("windows." + ext))
        lin = run(linux(command, capture, "-o", want))
        win = run(windows(command, capture, "-o", got))
        assert lin.returncode == 0 and win.returncode == 0, text(lin.stderr) + text(win.stderr)
        with open(want, "rb") as a, open(got, "rb") as b:
            expected, actual = a.read(), b.read()
        assert expected and b"\r\n" not in actual, command + ": CRLF line ends on Windows"
        if command == "csv":
            assert actual == expected, "csv: the Windows file differs from Linux's"
            continue
        lines_expected, lines_actual = expected.split(b"\n"), actual.split(b"\n")
        assert len(lines_actual) == len(lines_expected)
        for e, g in zip(lines_expected, lines_actual):
            te, tg = e.split(b" "), g.split(b" ")
            assert len(te) == len(tg), "bvh: a line differs in shape"
            for x, y in zip(te, tg):
                if x == y:
                    continue
                fx, fy = float(x), float(y)  # words that differ must be numbers, a step apart
                assert abs(fx - fy) <= 1e-5 * max(1.0, abs(fx)), "bvh: %r against %r" % (x, y)


def test_windows_serve_windows_record_decode_round_trip(tmp_path):
    capture = str(tmp_path / "win.bin")
    rec = serve_then_record(windows("serve", "--tcp", "0", "--frames", "270", "--kind", "bvh", "--avatars", "3",
                                    "--rate", "240", "--wait-clients", "1"), lambda a: windows("record", a, "-o", capture))
    assert "record: 270 frames" in text(rec.stderr), text(rec.stderr)
    win = run(windows("decode", capture))
    lin = run(linux("decode", capture))
    assert win.returncode == 0 and win.stdout == lin.stdout
    assert len(win.stdout.splitlines()) == 270
    assert "270 frames (bvh 270" in text(win.stderr) and "0 resyncs" in text(win.stderr), text(win.stderr)


def test_windows_serve_feeds_linux_record_over_tcp(tmp_path):
    capture = str(tmp_path / "mix.bin")
    rec = serve_then_record(windows("serve", "--tcp", "0", "--frames", "120", "--kind", "calc", "--avatars", "2",
                                    "--wait-clients", "1"), lambda a: linux("record", a, "-o", capture))
    assert "record: 120 frames" in text(rec.stderr), text(rec.stderr)
    dec = run(linux("decode", capture))
    assert "120 frames (bvh 0, bvh_string 0, calc 120" in text(dec.stderr), text(dec.stderr)


def test_windows_serve_feeds_linux_record_over_udp(tmp_path):
    capture = str(tmp_path / "udp.bin")
    port = free_udp_port()
    rec = subprocess.Popen(linux("record", "--udp", str(port), "-o", capture, "--frames", "40"),
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    server = subprocess.Popen(windows("serve", "--udp", "127.0.0.1:%d" % port, "--rate", "120", "--duration", "60"),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=wine_env())
    try:
        _, err = rec.communicate(timeout=TIMEOUT)
    finally:
        server.kill()
        server.communicate()
    # --frames stops at the end of the read that reached 40; a read may hold one datagram more.
    got = re.search(r"record: (\d+) frames", text(err))
    assert rec.returncode == 0 and got and int(got.group(1)) >= 40, text(err)
    dec = run(linux("decode", capture))
    n = got.group(1)
    assert "%s frames (bvh %s," % (n, n) in text(dec.stderr) and "0 undecodable" in text(dec.stderr), text(dec.stderr)


def test_linux_serve_feeds_windows_record(tmp_path):
    capture = str(tmp_path / "l2w.bin")
    rec = serve_then_record(linux("serve", "--tcp", "0", "--frames", "50", "--kind", "string", "--wait-clients", "1"),
                            lambda a: windows("record", a, "-o", capture))
    assert "record: 50 frames" in text(rec.stderr), text(rec.stderr)
    dec = run(linux("decode", capture))
    assert "50 frames (bvh 0, bvh_string 50" in text(dec.stderr), text(dec.stderr)
