"""End-to-end tests of issue 20 (the CLI half): hostile string frames and replies, output files that
must not be overwritten, one source and one value per option, outputs that vanish or stop reading,
inputs checked before they are read, `record` stopping without reading its capture back, IPv6, and
a `serve` that is full. Every byte is made here in Python (the wire format of docs/protocol.md),
independently of the C++ code; peers are loopback sockets, files are real files, FIFOs and links."""
import json
import os
import shutil
import signal
import socket
import struct
import subprocess
import threading
import time

import pytest

from test_decode import bvh_frame, random_values
from test_net_cli import CLI, TIMEOUT, run, start_server

import random

pytestmark = pytest.mark.skipif(not os.path.exists(CLI), reason="bin/axis-mocap not built")


def json_lines(res):
    return [json.loads(line) for line in res.stdout.decode().splitlines()]


def binary_frames(n, start=0):
    rng = random.Random(start)
    return b"".join(bvh_frame(random_values(rng, 180), 0, 0, frame_index=start + i) for i in range(n))


def record_sim(tmp_path, *args, name="take.axcap"):
    out = str(tmp_path / name)
    res = run("record", "--sim", "-o", out, *args)
    assert res.returncode == 0, res.stderr.decode()
    return out


# --- defect 3: every platform's NaN / infinity in string frames, no phantom avatar ------------

MSVC_TOKENS = ["-nan(ind)", "1.#QNAN", "-1.#IND", "1.#INF", "0x1p3"]


def string_frame(index, name, values):
    return ("%d %s %s ||\r\n" % (index, name, " ".join(values))).encode()


def test_msvc_nan_spellings_in_string_frames_decode_and_make_no_phantom_avatar(tmp_path):
    rng = random.Random(3)
    data = b""
    for i in range(120):
        values = ["%.6f" % rng.uniform(-90, 90) for _ in range(180)]
        values[10] = "500000"  # a value that reads as an index right before the odd token
        for k, token in enumerate(MSVC_TOKENS):
            values[11 + k] = token
        data += string_frame(0, "chr00", values)
    path = tmp_path / "msvc.raw"
    path.write_bytes(data)
    res = run("decode", str(path))
    assert res.returncode == 0, res.stderr.decode()
    lines = json_lines(res)
    print("\nMSVC-spelled string frames: %d of 120 decoded as avatar 0" %
          sum(1 for l in lines if l["avatar_index"] == 0))
    assert len(lines) == 120
    assert {(l["avatar_index"], l["avatar_name"]) for l in lines} == {(0, "chr00")}
    v = lines[0]["values"]
    assert v[10] == 500000
    assert v[11] is None and v[12] is None and v[13] is None  # NaN: null in JSON, as glibc's "nan"
    assert v[14] is None or v[14] > 3e38                       # 1.#INF: infinity, as "inf"
    assert v[15] == 8                                          # 0x1p3


def test_a_rejected_string_frame_never_lends_its_tail_to_a_new_frame(tmp_path):
    # A token no number is written with ("7up") kills its frame; "500000 7up ..." is not avatar
    # 500000. The next line's frame is found.
    bad = string_frame(0, "chr00", ["1.5", "500000", "7up", "2.5", "3.5"])
    good = string_frame(1, "chr01", ["1", "2", "3"])
    path = tmp_path / "bad.raw"
    path.write_bytes(bad + good)
    lines = json_lines(run("decode", str(path)))
    assert [(l["avatar_index"], l["avatar_name"]) for l in lines] == [(1, "chr01")]


# --- defects 4 and 10: the command client against a hostile server ---------------------------

def frame_message(text):
    body = text.encode() if isinstance(text, str) else text
    return struct.pack("<HHI", 0xD4DF, 0x004A, len(body)) + body + struct.pack("<H", 0xE4DF)


class HostileStudio(threading.Thread):
    """A TCP server that reads one remote command and answers with `reply(request)` bytes."""

    def __init__(self, reply):
        super().__init__(daemon=True)
        self.listener = socket.socket()
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(1)
        self.listener.settimeout(TIMEOUT)
        self.port = self.listener.getsockname()[1]
        self.reply = reply
        self.start()

    def run(self):
        conn, _ = self.listener.accept()
        conn.settimeout(TIMEOUT)
        data = b""
        while len(data) < 8 or len(data) < 10 + struct.unpack_from("<I", data, 4)[0]:
            chunk = conn.recv(65536)
            if not chunk:
                return
            data += chunk
        n = struct.unpack_from("<I", data, 4)[0]
        request = json.loads(data[8:8 + n])
        try:
            conn.sendall(self.reply(request))
            time.sleep(TIMEOUT)
        except OSError:
            pass
        conn.close()


def answer(request, **fields):
    return json.dumps(dict({"Command": request["Command"], "Index": request["Index"]}, **fields))


def test_a_notify_flood_never_loses_the_result_and_dropped_notifies_are_counted():
    def reply(request):
        notify = frame_message(json.dumps({"Type": "Notify", "RecordStarted": {"TakeName": "t"}}))
        return (frame_message(answer(request, Type="Response")) + notify * 5000 +
                frame_message(answer(request, Type="Result", Code=0, Message="")))

    studio = HostileStudio(reply)
    began = time.perf_counter()
    res = run("command", "127.0.0.1:%d" % studio.port, "zero-position", "--timeout", "2000")
    took = time.perf_counter() - began
    lines = json_lines(res)
    printed = sum(1 for l in lines if l["stage"] == "notify")
    err = res.stderr.decode()
    dropped = 0
    if "dropped" in err:
        dropped = int(err.split("warning: ")[1].split()[0])
    print("\nResponse, 5000 Notify, Result: rc %d in %.2f s, %d notify lines printed, %d counted as dropped"
          % (res.returncode, took, printed, dropped))
    assert res.returncode == 0, err
    assert [l["stage"] for l in lines if l["stage"] != "notify"] == ["response", "result"]
    assert printed + dropped == 5000


@pytest.mark.parametrize("body,why", [
    ('{"Type":"Result","Command":"ZeroPosition","Index":%d,"Index":%d,"Code":0}', "duplicate key"),
    ('{"Type":"Result","Command":"ZeroPosition","Index":%d,"Code":0,"Message":"\\ud800"}', "lone high surrogate"),
    ('{"Type":"Result","Command":"ZeroPosition","Index":%d,"Code":0} x', "trailing bytes"),
])
def test_a_rejected_reply_says_why_instead_of_no_reply(body, why):
    def reply(request):
        text = body % ((request["Index"],) * body.count("%d"))
        return frame_message(answer(request, Type="Response")) + frame_message(text)

    studio = HostileStudio(reply)
    res = run("command", "127.0.0.1:%d" % studio.port, "zero-position", "--timeout", "300")
    err = res.stderr.decode()
    assert res.returncode == 1
    assert why in err, err
    assert "rejected" in err


def test_every_valid_json_number_is_accepted_in_a_reply():
    def reply(request):
        return frame_message(answer(request, Type="Response")) + frame_message(
            '{"Type":"Result","Command":"%s","Index":%d,"Code":0,"Message":"","TimeStamp":1e-400,"Big":1e999}'
            % (request["Command"], request["Index"]))

    studio = HostileStudio(reply)
    res = run("command", "127.0.0.1:%d" % studio.port, "zero-position", "--timeout", "2000")
    assert res.returncode == 0, res.stderr.decode()
    assert [l["stage"] for l in json_lines(res)] == ["response", "result"]


# --- defect 7: outputs are never overwritten without --force, inputs never ----------------------

def test_outputs_refuse_an_existing_file_and_never_overwrite_their_input(tmp_path):
    take = record_sim(tmp_path, "--frames", "30")
    before = open(take, "rb").read()
    link = str(tmp_path / "link.axcap")
    os.link(take, link)
    rel = os.path.relpath(take)
    for args in (["csv", take, "-o", take], ["csv", take, "-o", link, "--force"],
                 ["replay", take, "--raw", "./" + rel, "--force"], ["bvh", take, "-o", link, "--force"]):
        res = run(*args)
        assert res.returncode == 1, args
        assert "never overwritten" in res.stderr.decode(), args
    # stdin as the input, the same file as the output
    with open(take, "rb") as f:
        res = subprocess.run([CLI, "csv", "-", "-o", take, "--force"], stdin=f, capture_output=True,
                             timeout=TIMEOUT)
    assert res.returncode == 1 and "never overwritten" in res.stderr.decode()
    assert open(take, "rb").read() == before
    # An existing other file: refused without --force, written with it.
    for args, out in ((["csv", take, "-o"], "rows.csv"), (["replay", take, "--raw"], "raw.bin"),
                      (["bvh", take, "-o"], "take.bvh")):
        path = tmp_path / out
        path.write_bytes(b"keep me")
        res = run(*args, str(path))
        assert res.returncode == 1 and "use --force" in res.stderr.decode(), args
        assert path.read_bytes() == b"keep me"
        res = run(*args, str(path), "--force")
        assert res.returncode == 0, res.stderr.decode()
        assert path.read_bytes() != b"keep me"


# --- defect 12: one source, one value per option ----------------------------------------------

def test_a_second_source_or_a_repeated_option_is_a_usage_error(tmp_path):
    out = str(tmp_path / "x.axcap")
    for args in (["record", "127.0.0.1:7001", "--sim", "-o", out],
                 ["record", "--sim", "127.0.0.1:7001", "-o", out],
                 ["record", "--udp", "7004", "--sim", "-o", out],
                 ["record", "--sim", "--frames", "5", "--frames", "6", "-o", out],
                 ["record", "--sim", "-o", out, "--output", out],
                 ["dump", "127.0.0.1:7001", "--sim"],
                 ["csv", "127.0.0.1:7001", "--sim"]):
        res = run(*args)
        assert res.returncode == 2, args
        err = res.stderr.decode()
        assert "more than one source" in err or "given twice" in err or "not both" in err, err
    assert not os.path.exists(out)


# --- defect 13: outputs that vanish or stop reading ---------------------------------------------

def test_record_fails_when_its_output_is_removed_during_the_run(tmp_path):
    for remove_folder in (False, True):
        folder = tmp_path / ("d%d" % remove_folder)
        folder.mkdir()
        out = folder / "take.axcap"
        proc = subprocess.Popen([CLI, "record", "--sim", "--duration", "30", "-o", str(out)],
                                stderr=subprocess.PIPE)
        deadline = time.time() + TIMEOUT
        while not out.exists() and time.time() < deadline:
            time.sleep(0.01)
        time.sleep(0.3)
        os.unlink(out)
        if remove_folder:
            os.rmdir(folder)
        _, err = proc.communicate(timeout=TIMEOUT)
        assert proc.returncode == 1, err.decode()
        assert "removed during the run" in err.decode()


def test_record_into_a_fifo_whose_reader_exits_fails_clearly_not_by_sigpipe(tmp_path):
    fifo = str(tmp_path / "pipe")
    os.mkfifo(fifo)
    proc = subprocess.Popen([CLI, "record", "--sim", "--rate", "240", "--avatars", "8", "--duration", "30",
                             "-o", fifo], stderr=subprocess.PIPE)
    with open(fifo, "rb") as reader:
        reader.read(4096)
    _, err = proc.communicate(timeout=TIMEOUT)
    assert proc.returncode == 1, (proc.returncode, err.decode())
    assert "Broken pipe" in err.decode()


def test_a_closed_stdout_is_a_clear_error_for_every_writer(tmp_path):
    take = record_sim(tmp_path, "--frames", "2000", "--avatars", "4")
    for args in (["decode", take], ["csv", take], ["replay", take, "--raw", "-", "--fast"]):
        proc = subprocess.Popen([CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        proc.stdout.read(10)
        proc.stdout.close()
        err = proc.stderr.read().decode()
        proc.wait(timeout=TIMEOUT)
        assert proc.returncode == 1, (args, proc.returncode, err)
        assert "cannot write" in err or "Broken pipe" in err, (args, err)


# --- defect 14: inputs are checked for kind and size before they are read -----------------------

def test_inputs_are_checked_for_kind_and_size_before_reading(tmp_path):
    res = run("serve", "--tcp", "0", "--bvh", "/dev/zero")
    assert res.returncode == 1 and "not a regular file" in res.stderr.decode(), res.stderr.decode()
    res = run("serve", "--tcp", "0", "--capture", "/dev/zero")
    assert res.returncode == 1 and "not a regular file" in res.stderr.decode(), res.stderr.decode()
    huge = tmp_path / "huge.bvh"
    with open(huge, "wb") as f:
        f.truncate(300 << 20)  # sparse: no disk used, but over the limit
    began = time.perf_counter()
    res = run("serve", "--tcp", "0", "--bvh", str(huge))
    assert res.returncode == 1 and "over the limit" in res.stderr.decode(), res.stderr.decode()
    print("\nserve --bvh of a 300 MiB file: refused in %.3f s" % (time.perf_counter() - began))


# --- defect 15: record keeps its count as it writes; stop never reads the capture back ----------

def stop_after_sigterm(tmp_path, size_mb, strace):
    """SIGTERM to exit time of `record` once its capture holds size_mb MiB; and whether it opened
    the capture for reading meanwhile (seen by strace attached to it, when strace works here)."""
    out = str(tmp_path / ("stop%d.axcap" % size_mb))
    proc = subprocess.Popen([CLI, "record", "--sim", "--rate", "240", "--avatars", "64", "-o", out,
                             "--progress", "0"], stderr=subprocess.PIPE)
    trace = str(tmp_path / ("trace%d.txt" % size_mb))
    tracer = None
    if strace:
        tracer = subprocess.Popen(["strace", "-f", "-qq", "-e", "trace=openat", "-o", trace, "-p", str(proc.pid)],
                                  stderr=subprocess.DEVNULL)
    deadline = time.time() + TIMEOUT
    while (not os.path.exists(out) or os.path.getsize(out) < size_mb << 20) and time.time() < deadline:
        time.sleep(0.02)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=TIMEOUT)
    took = time.perf_counter() - sent
    assert proc.returncode == 0, err.decode()
    reopened = False
    if tracer:
        tracer.wait(timeout=TIMEOUT)
        reopened = any(os.path.basename(out) in line and "O_RDONLY" in line for line in open(trace))
    return took, os.path.getsize(out), reopened


def strace_works():
    if not shutil.which("strace"):
        return False
    return subprocess.run(["strace", "-qq", "-o", os.devnull, "true"], capture_output=True).returncode == 0


def test_record_stops_without_reading_the_capture_back(tmp_path):
    # Timed without strace (it slows every system call); the re-read is looked for in a run of its own.
    small, small_size, _ = stop_after_sigterm(tmp_path, 1, False)
    large, large_size, _ = stop_after_sigterm(tmp_path, 24, False)
    print("\nrecord stop after SIGTERM: %.1f ms for %.1f MB, %.1f ms for %.1f MB (ratio %.2f)"
          % (small * 1e3, small_size / 1e6, large * 1e3, large_size / 1e6, large / small))
    if not strace_works():
        pytest.skip("strace unavailable here: the re-read at stop is not checked")
    _, _, reopened = stop_after_sigterm(tmp_path, 4, True)
    assert not reopened, "record opened its capture for reading at stop"


# --- serve's client limit is visible on both sides ------------------------------------------------

def test_a_client_over_serves_limit_is_told_and_record_does_not_exit_0(tmp_path):
    proc, port = start_server("serve", "--tcp", "0", "--rate", "60")
    clients = []
    try:
        for _ in range(16):
            clients.append(socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT))
        time.sleep(0.3)
        res = run("record", "127.0.0.1:%d" % port, "-o", str(tmp_path / "17.axcap"), "--duration", "5")
        err = res.stderr.decode()
        assert res.returncode == 1, err
        assert "at most 16 clients" in err and "refused" in err, err
    finally:
        proc.send_signal(signal.SIGTERM)
        _, serve_err = proc.communicate(timeout=TIMEOUT)
        for c in clients:
            c.close()
    assert "refused 1 client" in serve_err.decode(), serve_err.decode()


# --- IPv6 wherever IPv4 works -----------------------------------------------------------------------

def ipv6_loopback():
    try:
        s = socket.socket(socket.AF_INET6)
        s.bind(("::1", 0))
        s.close()
        return True
    except OSError:
        return False


@pytest.mark.skipif(not ipv6_loopback(), reason="no IPv6 loopback (::1) on this machine")
def test_ipv6_addresses_work_like_ipv4_ones(tmp_path):
    # record from serve, both on ::1 over TCP
    proc, port = start_server("serve", "--tcp", "0", "--host", "::1", "--frames", "600", "--rate", "240")
    try:
        out = str(tmp_path / "v6.axcap")
        res = run("record", "[::1]:%d" % port, "-o", out, "--frames", "60")
        err = res.stderr.decode()
        assert res.returncode == 0, err
        assert "connected ([::1]:%d)" % port in err
        lines = json_lines(run("decode", out))
        assert len(lines) >= 60 and lines[0]["avatar_name"] == "chr00"
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=TIMEOUT)
    # a remote command to serve on ::1
    proc, port = start_server("serve", "--tcp", "0", "--host", "::1")
    try:
        res = run("command", "[::1]:%d" % port, "zero-position")
        assert res.returncode == 0, res.stderr.decode()
        assert [l["stage"] for l in json_lines(res)] == ["response", "result"]
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=TIMEOUT)
    # serve's UDP stream to an IPv6 destination
    sink = socket.socket(socket.AF_INET6, socket.SOCK_DGRAM)
    sink.bind(("::1", 0))
    sink.settimeout(TIMEOUT)
    res = run("serve", "--udp", "[::1]:%d" % sink.getsockname()[1], "--frames", "5")
    assert res.returncode == 0, res.stderr.decode()
    data = sink.recv(65536)
    sink.close()
    assert data[:2] == b"\xff\xdd"
    # record --udp PORT receives IPv6 senders as well as IPv4 ones (one dual-stack socket)
    for host in ("::1", "127.0.0.1"):
        fam = socket.AF_INET6 if ":" in host else socket.AF_INET
        probe = socket.socket(fam, socket.SOCK_DGRAM)
        probe.bind((host, 0))
        port = probe.getsockname()[1]
        probe.close()
        out = str(tmp_path / ("udp%d.axcap" % fam))
        rec = subprocess.Popen([CLI, "record", "--udp", str(port), "-o", out, "--frames", "20"],
                               stderr=subprocess.PIPE)
        time.sleep(0.5)
        target = "[%s]:%d" % (host, port) if ":" in host else "%s:%d" % (host, port)
        res = run("serve", "--udp", target, "--frames", "200", "--rate", "240")
        assert res.returncode == 0, res.stderr.decode()
        _, err = rec.communicate(timeout=TIMEOUT)
        assert rec.returncode == 0, err.decode()
        assert len(json_lines(run("decode", out))) >= 20
    # "::1:7001" is ambiguous: brackets are required with a port
    assert run("record", "::1:7001", "-o", str(tmp_path / "x.axcap")).returncode == 2
