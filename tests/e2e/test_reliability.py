"""End-to-end tests of issue 11 (files and CLI half): writes are checked, captures survive damage
and mark reconnects, formats are sniffed without loss, peer text is escaped, outputs are checked,
signals stop `record` even while its output blocks, and the command line is strict.
Real files, pipes, FIFOs, a tiny tmpfs and loopback sockets; the capture layout is rebuilt here
with Python's struct and zlib (docs/capture_format.md), independently of the C++ code."""
import csv
import json
import os
import re
import signal
import socket
import struct
import subprocess
import threading
import time
import zlib

import pytest

from test_decode import bvh_frame, random_values
from test_net_cli import CLI, TIMEOUT, RawClient, run, start_server

import random

pytestmark = pytest.mark.skipif(not os.path.exists(CLI), reason="bin/axis-mocap not built")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def version_h():
    text = open(os.path.join(ROOT, "src", "core", "version.h")).read()
    return re.search(r'#define AXIS_MOCAP_VERSION "([^"]+)"', text).group(1)


# --- the capture layout, independently of the C++ ---------------------------------------------

def capture_header(version=2, transport=0):
    return b"AXMOCAP\0" + struct.pack("<HHB3sq8s", version, 32, transport, b"", 0, b"")


def chunk_v2(payload, t=0, ip=0, port=0, kind=0):
    h = b"CHNK" + struct.pack("<IqIHBBI", len(payload), t, ip, port, kind, 0, zlib.crc32(payload))
    return h + struct.pack("<I", zlib.crc32(h)) + payload


def chunk_v1(payload, t=0, ip=0, port=0):
    return b"CHNK" + struct.pack("<IQIHH", len(payload), t, ip, port, 0) + payload


def parse_v2(data):
    """[(offset, type, size)] of every chunk of a clean version 2 capture."""
    assert data[:8] == b"AXMOCAP\0" and struct.unpack_from("<H", data, 8)[0] == 2
    out, at = [], 32
    while at < len(data):
        size, = struct.unpack_from("<I", data, at + 4)
        out.append((at, data[at + 22], size))
        at += 32 + size
    assert at == len(data)
    return out


def frames(n, start=0, name="chr00"):
    rng = random.Random(start)
    return [bvh_frame(random_values(rng, 180), 0, 0, name=name, frame_index=start + i) for i in range(n)]


def decode(path_or_dash, **kw):
    return run("decode", path_or_dash, **kw)


def json_lines(res):
    return [json.loads(line) for line in res.stdout.decode().splitlines()]


def record_sim(tmp_path, *args, name="take.axcap"):
    out = str(tmp_path / name)
    res = run("record", "--sim", "-o", out, *args)
    return out, res


def recorded_count(stderr):
    m = re.search(r"record: (\d+) frames", stderr)
    assert m, stderr
    return int(m.group(1))


# --- 1. writes are checked ----------------------------------------------------------------------

def test_record_to_dev_full_fails_with_the_reason():
    if not os.path.exists("/dev/full"):
        pytest.skip("/dev/full is not available")
    res = run("record", "--sim", "-o", "/dev/full", "--duration", "1")
    assert res.returncode == 1, res.stderr.decode()
    assert b"No space left on device" in res.stderr


@pytest.fixture
def tiny_fs(tmp_path):
    """A 2 MiB tmpfs (root only); skipped visibly where mounting is not permitted."""
    mnt = tmp_path / "tiny"
    mnt.mkdir()
    res = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(mnt)], capture_output=True)
    if res.returncode != 0:
        pytest.skip("cannot mount a tmpfs: " + res.stderr.decode().strip())
    yield mnt
    subprocess.run(["umount", str(mnt)], check=True)


def test_record_on_a_full_filesystem_stops_and_reports_what_the_file_holds(tiny_fs):
    out = str(tiny_fs / "take.axcap")
    t0 = time.monotonic()
    res = run("record", "--sim", "--kind", "calc", "--avatars", "8", "--rate", "240", "-o", out, "--duration", "50")
    elapsed = time.monotonic() - t0
    err = res.stderr.decode()
    print("full disk: record stopped after %.2f s: %s" % (elapsed, err.strip().splitlines()[-1]))
    assert res.returncode == 1, err
    assert "No space left on device" in err
    assert "the capture is incomplete" in err
    reported = recorded_count(err)
    held = len(decode(out).stdout.splitlines())
    print("full disk: reported %d frames, the file holds %d" % (reported, held))
    assert reported == held
    assert held > 0


def test_record_flushes_the_capture_while_it_runs(tmp_path):
    """At 2 frames/s the 64 KiB file buffer would take minutes to fill; the file must grow anyway."""
    out = str(tmp_path / "slow.axcap")
    proc = subprocess.Popen([CLI, "record", "--sim", "--rate", "2", "-o", out], stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 20
        held = 0
        while time.monotonic() < deadline and held < 2:
            time.sleep(0.2)
            held = len(decode(out).stdout.splitlines())
        assert held >= 2, "no frame reached the file while record ran"
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=TIMEOUT)
    assert proc.returncode == 0, proc.stderr.read().decode()


# --- 2 and 7. capture format version 2 ------------------------------------------------------------

def test_a_flipped_bit_in_a_chunk_size_costs_only_that_chunk(tmp_path):
    out, res = record_sim(tmp_path, "--kind", "bvh", "--avatars", "2", "--rate", "240", "--frames", "400")
    assert res.returncode == 0, res.stderr.decode()
    data = bytearray(open(out, "rb").read())
    chunks = [c for c in parse_v2(data) if c[1] == 0]
    clean = json_lines(decode(out))
    offset, _, size = chunks[len(chunks) // 2]
    data[offset + 4 + 2] ^= 0x04  # one bit of the size field
    damaged = tmp_path / "damaged.axcap"
    damaged.write_bytes(bytes(data))
    res = decode(str(damaged))
    got = json_lines(res)
    err = res.stderr.decode()
    print("one flipped size bit: %d of %d frames kept (%d chunks)" % (len(got), len(clean), len(chunks)))
    assert res.returncode == 3, err
    assert "1 damaged chunk(s) (%d bytes) skipped" % (32 + size) in err
    # A chunk the simulator wrote holds one batch (one frame per avatar): at most those are lost.
    assert len(got) >= len(clean) - 2
    assert all(frame in clean for frame in got)


def test_version_1_captures_still_read(tmp_path):
    stream = b"".join(frames(6))
    v1 = capture_header(version=1) + b"".join(chunk_v1(stream[i:i + 500], t=i) for i in range(0, len(stream), 500))
    path = tmp_path / "old.axcap"
    path.write_bytes(v1)
    raw = tmp_path / "raw.bin"
    raw.write_bytes(stream)
    res = decode(str(path))
    assert res.returncode == 0, res.stderr.decode()
    assert res.stdout == decode(str(raw)).stdout
    assert len(res.stdout.splitlines()) == 6


class ReconnectingServer(threading.Thread):
    """First connection: 3 whole frames and the first half of a fourth, then close. Second
    connection: 5 other whole frames, then hold the connection until the client leaves."""

    def __init__(self):
        super().__init__(daemon=True)
        self.listener = socket.socket()
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(2)
        self.port = self.listener.getsockname()[1]
        self.first = frames(4, start=0)
        self.second = frames(5, start=100)
        self.start()

    def run(self):
        conn, _ = self.listener.accept()
        conn.sendall(b"".join(self.first[:3]) + self.first[3][:400])
        time.sleep(0.3)
        conn.close()
        conn, _ = self.listener.accept()
        conn.sendall(b"".join(self.second))
        conn.settimeout(TIMEOUT)
        try:
            conn.recv(1)
        except OSError:
            pass
        conn.close()


def test_reconnects_are_marked_so_no_frame_is_spliced(tmp_path):
    server = ReconnectingServer()
    out = str(tmp_path / "reconnect.axcap")
    res = run("record", "127.0.0.1:%d" % server.port, "-o", out, "--keep-going", "--frames", "8")
    err = res.stderr.decode()
    assert res.returncode == 0, err
    assert err.count("record: connected") == 2, err
    kinds = [c[1] for c in parse_v2(open(out, "rb").read())]
    assert kinds.count(1) == 2  # a boundary record at each connect
    for command in (["decode", out], ["replay", out, "--fast"]):
        got = [f["frame_index"] for f in json_lines(run(*command))]
        assert got == [0, 1, 2, 100, 101, 102, 103, 104], command
    assert recorded_count(err) == 8


# --- 3. format detection without loss ------------------------------------------------------------

def test_a_capture_on_stdin_a_fifo_or_dev_stdin_decodes_as_a_capture(tmp_path):
    out, res = record_sim(tmp_path, "--kind", "calc", "--rate", "240", "--frames", "50")
    assert res.returncode == 0, res.stderr.decode()
    reference = decode(out)
    assert reference.returncode == 0
    data = open(out, "rb").read()
    piped = subprocess.run([CLI, "decode", "-"], input=data, capture_output=True, timeout=TIMEOUT)
    assert piped.returncode == 0, piped.stderr.decode()
    assert "(capture file)" in piped.stderr.decode()
    assert piped.stdout == reference.stdout
    via_dev_stdin = subprocess.run([CLI, "decode", "/dev/stdin"], input=data, capture_output=True, timeout=TIMEOUT)
    assert via_dev_stdin.stdout == reference.stdout
    # A raw stream through a FIFO: the sniffed first bytes are not lost.
    raw = b"".join(frames(7))
    fifo = str(tmp_path / "fifo")
    os.mkfifo(fifo)
    proc = subprocess.Popen([CLI, "decode", fifo], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    with open(fifo, "wb") as w:
        w.write(raw)
    stdout, stderr = proc.communicate(timeout=TIMEOUT)
    assert proc.returncode == 0, stderr.decode()
    assert [f["frame_index"] for f in map(json.loads, stdout.decode().splitlines())] == list(range(7))


# --- 9. peer-controlled text ---------------------------------------------------------------------

EVIL = "\x1b]0;owned\x07\x1b[2J"


def test_avatar_names_with_terminal_escapes_are_printed_escaped(tmp_path):
    server, port = start_server("serve", "--tcp", "0", "--names", EVIL, "--rate", "120", "--duration", "30")
    try:
        rec = run("record", "127.0.0.1:%d" % port, "-o", str(tmp_path / "evil.axcap"), "--frames", "20")
        dump = run("dump", "127.0.0.1:%d" % port, "--duration", "2.5")
    finally:
        server.terminate()
        server.wait(timeout=TIMEOUT)
    for res in (rec, dump):
        text = res.stdout + res.stderr
        assert b"\x1b" not in text and b"\x07" not in text
        assert b"\\x1B]0;owned\\x07" in text


def test_csv_cells_that_would_be_formulas_are_neutralised(tmp_path):
    out, res = record_sim(tmp_path, "--kind", "calc", "--names", "=HYPERLINK(1),@SUM(A1),-1,+2,ok",
                          "--frames", "10")
    assert res.returncode == 0, res.stderr.decode()
    csv_path = tmp_path / "names.csv"
    res = run("csv", out, "-o", str(csv_path))
    assert res.returncode == 0, res.stderr.decode()
    names = {row[2] for row in list(csv.reader(open(csv_path, newline="")))[1:]}
    assert names == {"'=HYPERLINK(1)", "'@SUM(A1)", "'-1", "'+2", "ok"}


# --- 11. output errors --------------------------------------------------------------------------

def test_output_errors_give_a_non_zero_exit(tmp_path):
    if not os.path.exists("/dev/full"):
        pytest.skip("/dev/full is not available")
    out, res = record_sim(tmp_path, "--frames", "50")
    assert res.returncode == 0
    with open("/dev/full", "wb") as full:
        res = subprocess.run([CLI, "decode", out], stdout=full, stderr=subprocess.PIPE, timeout=TIMEOUT)
    assert res.returncode == 1 and b"No space left on device" in res.stderr
    res = run("replay", out, "--fast", "--raw", "/dev/full")
    assert res.returncode == 1 and b"No space left on device" in res.stderr
    res = run("csv", out, "-o", "/dev/full")
    assert res.returncode == 1 and b"No space left on device" in res.stderr
    for command in ("replay", "decode", "csv"):
        res = run(command, str(tmp_path))
        assert res.returncode == 1, command
        assert b"Is a directory" in res.stderr, command


# The record queue keeps this many seconds of the stream for a stalled reader
# (kRecordWindowSeconds, src/core/net/record_window.h).
RECORD_WINDOW_S = 5


def live_csv_with_stdout_unread_for(seconds):
    """csv's stdout is a pipe nobody reads for `seconds`: csv blocks and its record queue fills.
    16 performers of Calc frames at 240 Hz: the load the queue's byte bound (RecordQueue::kMaxBytes,
    256 MiB) holds for the whole window; 64 would hit that bound first."""
    proc = subprocess.Popen([CLI, "csv", "--sim", "--kind", "calc", "--avatars", "16", "--rate", "240",
                             "--duration", str(seconds + 1), "--progress", "0"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    time.sleep(seconds)
    stdout, stderr = proc.communicate(timeout=TIMEOUT)
    return proc.returncode, stderr.decode()


def test_live_csv_rides_out_a_stall_shorter_than_the_record_window():
    rc, err = live_csv_with_stdout_unread_for(RECORD_WINDOW_S - 2)
    assert "record queue overflow" not in err, err
    assert rc == 0, err


def test_live_csv_after_a_record_queue_overflow_exits_non_zero():
    rc, err = live_csv_with_stdout_unread_for(RECORD_WINDOW_S + 2)
    assert "record queue overflow" in err, err
    assert rc == 1


# --- 12. signals ---------------------------------------------------------------------------------

def blocked_record(tmp_path):
    """`record` writing into a FIFO whose reader never reads: its output blocks."""
    fifo = str(tmp_path / "blocked.fifo")
    os.mkfifo(fifo)
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
    proc = subprocess.Popen([CLI, "record", "--sim", "--kind", "calc", "--avatars", "4", "--rate", "240", "-o", fifo],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(2)  # far more than the FIFO holds
    assert proc.poll() is None
    return proc, reader


def test_sigint_stops_record_while_its_output_blocks(tmp_path):
    proc, reader = blocked_record(tmp_path)
    try:
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=TIMEOUT)
        print("SIGINT with blocked output: record exited after %.3f s" % (time.monotonic() - t0))
        assert proc.returncode == 1
        assert b"output is blocked" in proc.stderr.read()
    finally:
        os.close(reader)


def test_a_second_signal_exits_at_once(tmp_path):
    proc, reader = blocked_record(tmp_path)
    try:
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=TIMEOUT)
        print("second signal: record exited after %.3f s" % (time.monotonic() - t0))
        assert proc.returncode == 130
    finally:
        os.close(reader)


def test_sigterm_stops_record_cleanly(tmp_path):
    out = str(tmp_path / "term.axcap")
    proc = subprocess.Popen([CLI, "record", "--sim", "--rate", "120", "-o", out], stderr=subprocess.PIPE)
    time.sleep(1)
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=TIMEOUT)
    err = proc.stderr.read().decode()
    assert proc.returncode == 0, err
    assert recorded_count(err) == len(decode(out).stdout.splitlines()) > 0


# --- 13. replay speed and times -----------------------------------------------------------------

@pytest.mark.parametrize("speed", ["nan", "inf", "0", "-1", "1e-300", "abc", "0x10"])
def test_replay_rejects_a_bad_speed(tmp_path, speed):
    res = run("replay", str(tmp_path / "any.axcap"), "--speed", speed)
    assert res.returncode == 2
    assert b"--speed" in res.stderr


def test_chunk_times_near_2_63_stay_finite_and_ordered(tmp_path):
    stream = frames(3)
    v1 = capture_header(version=1) + chunk_v1(stream[0], t=0) + chunk_v1(stream[1], t=2**63 - 1) + \
        chunk_v1(stream[2], t=2**64 - 1)
    path = tmp_path / "times.axcap"
    path.write_bytes(v1)
    out = tmp_path / "times.csv"
    res = run("csv", str(path), "-o", str(out))
    assert res.returncode == 0, res.stderr.decode()
    times = [float(r[0]) for r in list(csv.reader(open(out, newline="")))[1:]]
    assert len(times) == 3
    assert times[0] == 0 and times[1] > 1e9 and times[1] == times[2]  # clamped, not negative


def test_replay_waits_for_a_far_future_chunk_instead_of_overflowing(tmp_path):
    """A chunk time of 2^63 - 1 ns must mean "far in the future" (clamped), not wrap to the past."""
    stream = frames(2)
    path = tmp_path / "far.axcap"
    path.write_bytes(capture_header(version=1) + chunk_v1(stream[0], t=0) + chunk_v1(stream[1], t=2**63 - 1))
    proc = subprocess.Popen([CLI, "replay", str(path), "--speed", "1000000"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    first = proc.stdout.readline()
    assert json.loads(first)["frame_index"] == 0
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    rest, err = proc.communicate(timeout=TIMEOUT)
    assert proc.returncode == 0, err.decode()
    assert rest == b""  # the second frame is 1152 s away at this speed, not overdue
    assert b"replay: 1 frames" in err


# --- 14. number and option parsing --------------------------------------------------------------

@pytest.mark.parametrize("args,option", [
    (["serve", "--tcp", "abc"], "--tcp"),
    (["serve", "--tcp", "70000"], "--tcp"),
    (["serve", "--tcp", "-1"], "--tcp"),
    (["replay", "x.axcap", "--tcp", "65536"], "--tcp"),
    (["record", "--sim", "-o", "x", "--duration", "abc"], "--duration"),
    (["record", "--sim", "-o", "x", "--frames", "12abc"], "--frames"),
    (["record", "--udp", "99999", "-o", "x"], "--udp"),
    (["record", "127.0.0.1:99999", "-o", "x"], "HOST:PORT"),
    (["csv", "x.axcap", "--skeleton", "foo"], "--skeleton"),
    (["csv", "x.axcap", "--avatar", "1.5"], "--avatar"),
    (["serve", "--rate", "0"], "--rate"),
    (["serve", "--split", "1e3"], "--split"),
    (["dump", "--sim", "--bogus"], "--bogus"),
    (["bvh", "x.axcap", "-o", "x.bvh", "--avatar", "-1"], "--avatar"),
    (["bvh", "x.axcap", "-o", "x.bvh", "--rate", "nan"], "--rate"),
    (["bvh", "x.axcap", "-o", "x.bvh", "--skeleton", "foo"], "--skeleton"),
    (["command", "127.0.0.1:7001", "zero-position", "--timeout", "5s"], "--timeout"),
    (["command", "127.0.0.1:7001", "zero-position", "--udp", "70000"], "--udp"),
    (["command", "127.0.0.1:99999", "zero-position"], "HOST:PORT"),
])
def test_bad_numbers_and_options_are_rejected_naming_the_option(args, option):
    res = run(*args)
    assert res.returncode == 2, res.stderr.decode()
    # The first line is the error itself (not a usage text that happens to list the option).
    first = res.stderr.splitlines()[0]
    assert first.startswith(b"axis-mocap %s: " % args[0].encode()) and option.encode() in first, first
    assert res.stdout == b""


@pytest.mark.parametrize("command", ["serve", "record", "replay", "dump", "csv", "decode", "bench", "bvh",
                                     "command"])
def test_help_goes_to_stdout_and_version_exists(command):
    res = run(command, "--help")
    assert res.returncode == 0
    assert res.stdout.startswith(b"usage: axis-mocap " + command.encode())
    assert res.stderr == b""
    res = run(command, "--version")
    assert res.returncode == 0 and res.stdout.decode() == "axis-mocap %s\n" % version_h()


@pytest.mark.parametrize("command", ["serve", "record", "replay", "csv"])
def test_help_says_what_frames_counts_once(command):
    # add_frames_option is the one home of the shared meaning; a command's own text once repeated it.
    lines = [l for l in run(command, "--help").stdout.decode().splitlines() if l.strip().startswith("--frames")]
    assert len(lines) == 1
    assert lines[0].count("every avatar") == 1, lines[0]


def test_top_level_help_and_version():
    res = run("--help")
    assert res.returncode == 0 and b"commands:" in res.stdout
    res = run("--version")
    assert res.returncode == 0 and res.stdout.decode() == "axis-mocap %s\n" % version_h()
    res = run("nonsense")
    assert res.returncode == 2


# --- 15. no silent surprises --------------------------------------------------------------------

def test_record_refuses_to_overwrite_without_force(tmp_path):
    out = tmp_path / "take.axcap"
    out.write_bytes(b"precious")
    res = run("record", "--sim", "-o", str(out), "--frames", "5")
    assert res.returncode == 1 and b"--force" in res.stderr
    assert out.read_bytes() == b"precious"
    res = run("record", "--sim", "-o", str(out), "--frames", "5", "--force")
    assert res.returncode == 0, res.stderr.decode()
    assert len(decode(str(out)).stdout.splitlines()) >= 5


def test_replay_tcp_waits_for_a_client_unless_no_wait(tmp_path):
    out, res = record_sim(tmp_path, "--rate", "240", "--frames", "60")
    assert res.returncode == 0
    whole = run("replay", out, "--fast", "--raw", "-").stdout
    server, port = start_server("replay", out, "--tcp", "0")
    time.sleep(1)  # longer than the capture lasts: without waiting, the client would miss frames
    client = RawClient(port)
    server.wait(timeout=TIMEOUT)
    client.join(timeout=TIMEOUT)
    assert bytes(client.data) == whole
    assert b"waiting for 1 client" in server.stderr.read()
    res = run("replay", out, "--tcp", "0", "--no-wait")
    assert res.returncode == 0, res.stderr.decode()
    assert b"waiting" not in res.stderr


def test_csv_sim_kind_calc_writes_calc_rows(tmp_path):
    out = tmp_path / "sim.csv"
    res = run("csv", "--sim", "--kind", "calc", "--frames", "5", "-o", str(out))
    assert res.returncode == 0, res.stderr.decode()
    rows = list(csv.reader(open(out, newline="")))
    assert len(rows) == 6
    assert "Hips-Sensor-Quat-x" in rows[0]


def test_zero_frames_or_rows_give_a_warning_with_a_hint(tmp_path):
    empty = tmp_path / "empty.bin"
    empty.write_bytes(b"just some text, no frames\n")
    res = decode(str(empty))
    assert res.returncode == 0 and b"warning: 0 frames" in res.stderr
    res = run("replay", str(empty), "--fast")
    assert res.returncode == 0 and b"warning: 0 frames" in res.stderr
    res = run("csv", str(empty))
    assert res.returncode == 0 and b"warning: 0 rows" in res.stderr
    out, res = record_sim(tmp_path, "--kind", "calc", "--frames", "5")
    res = run("csv", out, "--kind", "bvh")
    assert b"warning: 0 rows" in res.stderr and b"--kind" in res.stderr
    # A TCP server that accepts and sends nothing.
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(1)
    res = run("record", "127.0.0.1:%d" % listener.getsockname()[1], "-o", str(tmp_path / "none.axcap"),
              "--duration", "0.5")
    listener.close()
    assert res.returncode == 0 and b"warning: 0 frames" in res.stderr


def test_frames_means_decoded_frames_in_every_command(tmp_path):
    server, port = start_server("serve", "--tcp", "0", "--avatars", "3", "--rate", "240", "--frames", "30",
                                "--wait-clients", "1")
    client = RawClient(port)
    server.wait(timeout=TIMEOUT)
    client.join(timeout=TIMEOUT)
    live = tmp_path / "live.bin"
    live.write_bytes(bytes(client.data))
    assert len(decode(str(live)).stdout.splitlines()) == 30
    out, res = record_sim(tmp_path, "--avatars", "3", "--rate", "240", "--frames", "30")
    assert recorded_count(res.stderr.decode()) >= 30
    res = run("csv", out, "--frames", "30")
    assert len(res.stdout.splitlines()) == 31
    res = run("replay", out, "--fast", "--frames", "30")
    assert len(res.stdout.splitlines()) == 30


def test_long_runs_print_progress(tmp_path):
    out, res = record_sim(tmp_path, "--rate", "60", "--duration", "2", "--progress", "0.5")
    assert len(re.findall(rb"record: \d+ s, \d+ frames", res.stderr)) >= 2, res.stderr.decode()
    res = run("replay", out, "--progress", "0.5")
    assert len(re.findall(rb"replay: \d+ s, \d+ frames", res.stderr)) >= 2, res.stderr.decode()
    res = run("csv", "--sim", "--duration", "2", "--progress", "0.5")
    assert len(re.findall(rb"csv: \d+ s, \d+ rows", res.stderr)) >= 2, res.stderr.decode()


def test_serve_logs_clients_connecting_and_leaving():
    server, port = start_server("serve", "--tcp", "0", "--rate", "60", "--duration", "30")
    try:
        s = socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT)
        s.recv(100)
        time.sleep(0.3)
        s.close()
        time.sleep(0.5)
    finally:
        server.send_signal(signal.SIGINT)
        server.wait(timeout=TIMEOUT)
    err = server.stderr.read().decode()
    assert "serve: client connected (1 connected)" in err, err
    assert "serve: client left (0 connected)" in err, err
