"""The Linux arm64 CLI of the release build, run under qemu-user on this x86_64 machine.

Axis Studio's stream on 127.0.0.1 from the arm64 `serve`, received at once by a plain Python client
and the arm64 `record`; then the arm64 `decode` of the live bytes must print exactly what the
x86_64 CLI prints for them, the capture must hold exactly the live bytes, and decoding the capture
must print the same frames. The CLI is the zip's cli/linux-arm64/axis-mocap (else the build's,
build/zig-linux-arm64/cli/axis-mocap); it is dynamically linked against glibc, so qemu gets an arm64
sysroot: $QEMU_LD_PREFIX, else Debian's /usr/aarch64-linux-gnu (libc6-arm64-cross, which
g++-aarch64-linux-gnu brings). Skips with the reason when qemu-aarch64, the sysroot or a CLI is
missing.
"""
import os
import shutil
import subprocess
import sys
import zipfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, os.path.join(ROOT, "tests", "e2e"))
from test_net_cli import RawClient  # noqa: E402  (reads a TCP stream until the server closes)
from version import version  # noqa: E402

ZIP = os.path.join(ROOT, "dist", "axis_mocap-%s.zip" % version())
TIMEOUT = 120  # qemu runs the CLI several times slower than the machine


def from_zip_or_build(arcname, built, tmp_path_factory):
    if os.path.isfile(ZIP):
        with zipfile.ZipFile(ZIP) as zf:
            if arcname in zf.namelist():
                path = zf.extract(arcname, tmp_path_factory.mktemp("cli"))
                os.chmod(path, 0o755)
                return path
    path = os.path.join(ROOT, built)
    return path if os.path.isfile(path) else None


@pytest.fixture(scope="module")
def arm64(tmp_path_factory):
    qemu = shutil.which("qemu-aarch64") or shutil.which("qemu-aarch64-static")
    if not qemu:
        pytest.skip("qemu-aarch64 not installed (Debian: qemu-user)")
    sysroot = os.environ.get("QEMU_LD_PREFIX") or "/usr/aarch64-linux-gnu"
    if not os.path.isfile(os.path.join(sysroot, "lib", "ld-linux-aarch64.so.1")):
        pytest.skip("no arm64 glibc sysroot at %s (Debian: libc6-arm64-cross, or set QEMU_LD_PREFIX)" % sysroot)
    cli = from_zip_or_build("cli/linux-arm64/axis-mocap", "build/zig-linux-arm64/cli/axis-mocap", tmp_path_factory)
    if not cli:
        pytest.skip("no arm64 CLI: neither %s nor build/zig-linux-arm64/cli/axis-mocap "
                    "(scons toolchain=zig arch=arm64 cli)" % os.path.relpath(ZIP, ROOT))
    probe = subprocess.run([qemu, "-L", sysroot, cli, "help"], capture_output=True, timeout=TIMEOUT)
    assert probe.returncode == 0 and b"usage: axis-mocap" in probe.stdout, probe.stderr.decode()[-2000:]
    return [qemu, "-L", sysroot, cli]


@pytest.fixture(scope="module")
def x86_64(tmp_path_factory):
    cli = from_zip_or_build("cli/linux-x86_64/axis-mocap", "bin/axis-mocap", tmp_path_factory)
    if not cli:
        pytest.skip("no x86_64 CLI to compare with (scons tests)")
    return [cli]


@pytest.mark.parametrize("kind", ["bvh", "calc"])
def test_arm64_serve_record_decode_round_trip(arm64, x86_64, tmp_path, kind):
    frames = 120
    server = subprocess.Popen(arm64 + ["serve", "--tcp", "0", "--kind", kind, "--avatars", "2", "--rate", "240",
                                       "--frames", str(frames), "--wait-clients", "2"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        line = server.stdout.readline().decode()
        assert line.startswith("serving tcp "), line + server.stderr.read().decode()
        port = int(line.rsplit(":", 1)[1])
        client = RawClient(port)
        capture = str(tmp_path / "take.axcap")
        rec = subprocess.run(arm64 + ["record", "127.0.0.1:%d" % port, "-o", capture], capture_output=True,
                             timeout=TIMEOUT)
        assert rec.returncode == 0, rec.stderr.decode()
        assert "record: %d frames" % frames in rec.stderr.decode(), rec.stderr.decode()
        assert server.wait(timeout=TIMEOUT) == 0
        client.join(timeout=TIMEOUT)
    finally:
        if server.poll() is None:
            server.kill()
            server.wait()
    live = tmp_path / "live.bin"
    live.write_bytes(bytes(client.data))

    arm_json = subprocess.run(arm64 + ["decode", str(live)], capture_output=True, timeout=TIMEOUT)
    assert arm_json.returncode == 0, arm_json.stderr.decode()
    assert len(arm_json.stdout.decode().splitlines()) == frames
    ref_json = subprocess.run(x86_64 + ["decode", str(live)], capture_output=True, timeout=TIMEOUT)
    assert ref_json.returncode == 0
    assert arm_json.stdout == ref_json.stdout, "the arm64 decode differs from the x86_64 one"
    raw = subprocess.run(arm64 + ["replay", capture, "--fast", "--raw", "-"], capture_output=True, timeout=TIMEOUT)
    assert raw.returncode == 0 and raw.stdout == live.read_bytes(), "the capture is not the live bytes"
    from_capture = subprocess.run(arm64 + ["decode", capture], capture_output=True, timeout=TIMEOUT)
    assert from_capture.returncode == 0 and from_capture.stdout == arm_json.stdout
