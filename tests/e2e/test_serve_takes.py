"""End-to-end tests of issue 20 for `axis-mocap serve` (defects 8, 9 and 11): StartRecored never
truncates a take (a reused name gets a fresh numbered file, and the Result names it), a take
never holds up the stream or a SIGTERM, and a calibration Cancel cancels, in bounded memory.
Real loopback sockets; the command messages are made here with Python's struct and json
(protocol.md §14), independently of the C++ code. Figures are printed (pytest -s)."""
import json
import os
import re
import signal
import socket
import struct
import subprocess
import threading
import time

import pytest

from hung_fs import HungFs
from test_net_cli import CLI, TIMEOUT, run, start_server
from test_reliability import parse_v2

pytestmark = pytest.mark.skipif(not os.path.exists(CLI), reason="bin/axis-mocap not built")

HEAD = struct.pack("<HH", 0xD4DF, 0x004A)
TAIL = struct.pack("<H", 0xE4DF)


def message(obj):
    body = json.dumps(obj).encode()
    return HEAD + struct.pack("<I", len(body)) + body + TAIL


class Remote(threading.Thread):
    """A TCP client of `serve` that sends commands and collects every reply (frames are read and
    counted as bytes, messages are found by their framing)."""

    def __init__(self, port):
        super().__init__(daemon=True)
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT)
        self.lock = threading.Condition()
        self.replies = []
        self.stream = bytearray()
        self.index = 1000
        self.start()

    def run(self):
        buf = bytearray()
        while True:
            try:
                chunk = self.sock.recv(65536)
            except OSError:
                break
            if not chunk:
                break
            buf += chunk
            found = []
            while True:
                at = buf.find(HEAD)
                if at < 0:
                    del buf[:max(0, len(buf) - 3)]
                    break
                if len(buf) < at + 8:
                    del buf[:at]
                    break
                n, = struct.unpack_from("<I", buf, at + 4)
                if n > 1 << 20:
                    del buf[:at + 1]
                    continue
                if len(buf) < at + 10 + n:
                    del buf[:at]
                    break
                if buf[at + 8 + n:at + 10 + n] == TAIL:
                    try:
                        found.append(json.loads(bytes(buf[at + 8:at + 8 + n])))
                    except ValueError:
                        pass
                    del buf[:at + 10 + n]
                else:
                    del buf[:at + 1]
            if found:
                with self.lock:
                    self.replies += found
                    self.lock.notify_all()

    def send(self, command, **params):
        self.index += 1
        self.sock.sendall(message(dict(Type="Command", Command=command, Index=self.index, TimeStamp=0, **params)))
        return self.index

    def wait(self, pred, timeout=10):
        end = time.monotonic() + timeout
        with self.lock:
            while True:
                hit = [r for r in self.replies if pred(r)]
                if hit:
                    return hit[0]
                left = end - time.monotonic()
                if left <= 0:
                    return None
                self.lock.wait(left)

    def result(self, index, timeout=10):
        return self.wait(lambda r: r.get("Type") == "Result" and r.get("Index") == index, timeout)

    def notify(self, what, timeout=10):
        return self.wait(lambda r: r.get("Type") == "Notify" and what in r, timeout)

    def close(self):
        try:
            self.sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass
        self.sock.close()


def decoded_frames(path):
    res = run("decode", str(path))
    assert res.returncode == 0, res.stderr.decode()
    return res.stdout.splitlines()


def stop(server):
    server.send_signal(signal.SIGTERM)
    server.wait(timeout=TIMEOUT)
    return server.stderr.read().decode()


def record_take(remote, name=None, seconds=0.3):
    params = {} if name is None else {"TakeName": name}
    start = remote.result(remote.send("StartRecored", **params))
    assert start is not None and start["Code"] == 0, start
    time.sleep(seconds)
    done = remote.result(remote.send("StopRecored"))
    assert done is not None and done["Code"] == 0, done
    return start, done


# --- 8. StartRecored never truncates a take -------------------------------------------------------

def test_a_reused_take_name_gets_a_fresh_numbered_file_and_the_reply_names_it(tmp_path):
    server, port = start_server("serve", "--tcp", "0", "--take-dir", str(tmp_path))
    remote = Remote(port)
    try:
        start, _ = record_take(remote, "scene")
        first = tmp_path / "scene.axcap"
        kept = first.read_bytes()
        assert start["Message"] == str(first)
        assert len(decoded_frames(first)) >= 5
        # An existing file of any kind is never opened: a symlink (to a file outside the take
        # folder) and a FIFO are left alone too.
        outside = tmp_path.parent / (tmp_path.name + "-outside.txt")
        outside.write_bytes(b"keep me")
        os.symlink(outside, tmp_path / "linked.axcap")
        os.mkfifo(tmp_path / "fifo.axcap")
        remote.replies.clear()
        start, _ = record_take(remote, "scene")
        second = tmp_path / "scene-2.axcap"
        assert start["Message"] == str(second), start
        assert remote.notify("RecordStarted")["RecordStarted"]["TakeName"] == "scene-2"
        assert remote.notify("RecordFinished")["RecordFinished"]["TakeName"] == "scene-2"
        assert first.read_bytes() == kept
        assert len(decoded_frames(second)) >= 5
        for name in ("linked", "fifo"):
            start, _ = record_take(remote, name, 0.1)
            assert start["Message"] == str(tmp_path / (name + "-2.axcap")), start
        assert outside.read_bytes() == b"keep me"
        print("\nreused TakeName 'scene': first take kept (%d bytes), second in %s" % (len(kept), second.name))
    finally:
        remote.close()
        err = stop(server)
    assert "serve: take '%s' finished" % second in err, err


def test_default_take_names_go_on_past_the_takes_of_an_earlier_run(tmp_path):
    paths = []
    for run_no in range(2):
        server, port = start_server("serve", "--tcp", "0", "--take-dir", str(tmp_path))
        remote = Remote(port)
        try:
            for _ in range(2):
                start, _ = record_take(remote, None, 0.2)
                paths.append(start["Message"])
                if run_no == 0 and len(paths) == 1:
                    first = open(paths[0], "rb").read()
        finally:
            remote.close()
            stop(server)
    assert paths == [str(tmp_path / ("take%d.axcap" % n)) for n in (1, 2, 3, 4)], paths
    assert open(paths[0], "rb").read() == first
    for p in paths:
        assert len(decoded_frames(p)) >= 3


# --- 9. a take never holds up the stream or a signal -----------------------------------------------

def frames_of(data, tmp_path, name):
    path = tmp_path / name
    path.write_bytes(bytes(data))
    return len(decoded_frames(path))


def test_a_take_on_a_fifo_neither_freezes_the_stream_for_others_nor_delays_sigterm(tmp_path):
    fifo = tmp_path / "blocked.axcap"
    os.mkfifo(fifo)  # nobody reads it: opening it for writing would block for ever
    server, port = start_server("serve", "--tcp", "0", "--rate", "60", "--take-dir", str(tmp_path))
    remote = Remote(port)
    unblock = None
    try:
        remote.send("StartRecored", TakeName="blocked")
        time.sleep(0.05)
        frames = frames_received(port, 3, tmp_path)  # about 180 at 60 Hz
        result = remote.wait(lambda r: r.get("Type") == "Result" and r.get("Command") == "StartRecored", 3)
        t0 = time.monotonic()
        server.send_signal(signal.SIGTERM)
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            unblock = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)  # let the old serve go
            server.wait(timeout=TIMEOUT)
        latency = time.monotonic() - t0
        print("\ntake on a FIFO: the other client got %d of ~180 frames in 3 s; SIGTERM took %.3f s"
              % (frames, latency))
        assert frames >= 150, frames
        assert latency < 1.5, latency
        assert result is not None and result["Code"] == 0, result
        assert result["Message"] == str(tmp_path / "blocked-2.axcap")
    finally:
        remote.close()
        if server.poll() is None:
            unblock = unblock or os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
            server.kill()
            server.wait(timeout=TIMEOUT)
        if unblock is not None:
            os.close(unblock)


def test_sigterm_is_prompt_while_a_take_records_and_the_take_is_complete(tmp_path):
    server, port = start_server("serve", "--tcp", "0", "--rate", "240", "--avatars", "8", "--take-dir",
                                str(tmp_path))
    remote = Remote(port)
    try:
        start = remote.result(remote.send("StartRecored", TakeName="long"))
        assert start["Code"] == 0, start
        time.sleep(1.5)
    finally:
        t0 = time.monotonic()
        err = stop(server)
        latency = time.monotonic() - t0
        remote.close()
    print("\nSIGTERM while a 240 Hz x 8 take records: serve exited after %.3f s" % latency)
    assert latency < 1.5
    m = re.search(r"serve: take '%s' closed at shutdown: (\d+) chunks" % re.escape(str(tmp_path / "long.axcap")), err)
    assert m, err
    # Every chunk the writer counted is in the file, whole (parse_v2 checks the layout).
    assert len(parse_v2((tmp_path / "long.axcap").read_bytes())) == int(m.group(1)) > 0
    assert len(decoded_frames(tmp_path / "long.axcap")) >= int(m.group(1))


@pytest.fixture
def hung_share(tmp_path):
    """A take folder whose writes (after the first `answered` ones) hang, like a share whose
    server went away (hung_fs.py); skipped visibly where FUSE cannot be mounted."""
    mounted = []

    def make(answered):
        mnt = tmp_path / ("share%d" % len(mounted))
        mnt.mkdir()
        try:
            mounted.append(HungFs(mnt, answered_writes=answered).mount())
        except OSError as e:
            pytest.skip("cannot mount a FUSE file system: %s" % e)
        return mounted[-1]

    yield make
    for fs in mounted:
        fs.unmount()


def frames_received(port, seconds, tmp_path):
    """Frames another client decodes from what it receives in `seconds`."""
    got = bytearray()
    other = socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT)
    other.settimeout(0.2)
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            chunk = other.recv(1 << 20)
        except socket.timeout:
            continue
        if not chunk:
            break
        got += chunk
    other.close()
    return frames_of(got, tmp_path, "other.bin")


def sigterm(server, fs):
    """SIGTERM latency; an old serve stuck in the share is let go after 10 s."""
    t0 = time.monotonic()
    server.send_signal(signal.SIGTERM)
    try:
        server.wait(timeout=10)
    except subprocess.TimeoutExpired:
        fs.release()
        server.wait(timeout=TIMEOUT)
    return time.monotonic() - t0


RATE, AVATARS = 240, 8  # about 2.9 MB/s: the take queue fills within seconds


def test_a_take_on_a_hung_share_holds_up_neither_the_stream_nor_stop_nor_sigterm(tmp_path, hung_share):
    fs = hung_share(1)  # the header is written, then every write hangs
    server, port = start_server("serve", "--tcp", "0", "--rate", str(RATE), "--avatars", str(AVATARS),
                                "--take-dir", fs.path)
    remote = Remote(port)
    try:
        baseline = frames_received(port, 3, tmp_path)  # the same client, before the take
        start = remote.result(remote.send("StartRecored", TakeName="hung"), 5)
        frames = frames_received(port, 3, tmp_path)
        t0 = time.monotonic()
        stop_result = remote.result(remote.send("StopRecored"), 10)
        stop_s = time.monotonic() - t0
        waiting = fs.waiting_writes()
    finally:
        remote.close()
        latency = sigterm(server, fs)
    err = server.stderr.read().decode()
    print("\ntake on a hung share: the other client got %d frames in 3 s (%d in 3 s before the take; %d at "
          "full rate); StopRecored answered after %.2f s; SIGTERM took %.3f s; %d writes hanging"
          % (frames, baseline, 3 * RATE * AVATARS, stop_s, latency, waiting))
    assert start is not None and start["Code"] == 0, start
    assert start["Message"] == os.path.join(fs.path, "hung.axcap")
    assert waiting >= 1
    # Frozen, it got 16 frames; a sanitizer build on a loaded machine streams a little slower while
    # the writer works, hence the margin.
    assert frames >= 0.5 * baseline > 0, (frames, baseline)
    assert stop_result is not None and stop_result["Code"] == 6, stop_result
    assert "blocked" in stop_result["Message"] and "abandoned" in stop_result["Message"], stop_result
    assert latency < 1.5, latency
    assert "is losing chunks" in err, err
    assert server.returncode == 1 and "1 take(s) incomplete" in err, err


def test_sigterm_is_prompt_while_a_take_hangs_on_a_share(tmp_path, hung_share):
    fs = hung_share(1)
    server, port = start_server("serve", "--tcp", "0", "--rate", str(RATE), "--avatars", str(AVATARS),
                                "--take-dir", fs.path)
    remote = Remote(port)
    try:
        start = remote.result(remote.send("StartRecored", TakeName="hung"), 5)
        time.sleep(1.5)
    finally:
        remote.close()
        latency = sigterm(server, fs)
    err = server.stderr.read().decode()
    print("\nSIGTERM while a take hangs on a share: serve exited after %.3f s" % latency)
    assert start is not None and start["Code"] == 0, start
    assert latency < 1.5, latency
    assert "abandoned at shutdown: its writer is blocked" in err, err
    assert server.returncode == 1, err


def test_a_take_whose_open_hangs_is_answered_and_no_second_writer_piles_up(tmp_path, hung_share):
    fs = hung_share(0)  # even the header write hangs
    server, port = start_server("serve", "--tcp", "0", "--rate", "60", "--take-dir", fs.path)
    remote = Remote(port)
    try:
        t0 = time.monotonic()
        start = remote.result(remote.send("StartRecored", TakeName="never"), 10)
        answered = time.monotonic() - t0
        again = remote.result(remote.send("StartRecored", TakeName="next"), 5)
        frames = frames_received(port, 1, tmp_path)
    finally:
        remote.close()
        latency = sigterm(server, fs)
    print("\na take whose open hangs: answered after %.2f s; the other client got %d of ~60 frames in 1 s; "
          "SIGTERM took %.3f s" % (answered, frames, latency))
    assert start is not None and start["Code"] == 6 and "did not finish" in start["Message"], start
    assert again is not None and again["Code"] == 6 and "still blocked" in again["Message"], again
    assert frames >= 45
    assert latency < 1.5


# --- 11. calibration Cancel ------------------------------------------------------------------------

def test_cancel_ends_the_running_calibration_with_the_cancelled_code(tmp_path):
    server, port = start_server("serve", "--tcp", "0", "--calibration-step", "200")
    remote = Remote(port)
    try:
        calib = remote.send("CalibrateMotion", RunModel="Auto")
        assert remote.wait(lambda r: r.get("Index") == calib and r.get("ExtraType") == "PreparePoses")
        cancel = remote.send("CalibrateMotion", Operation="Cancel")
        ended = remote.result(calib, 5)
        cancelled = remote.result(cancel, 5)
        assert ended is not None and ended["Code"] == 8 and ended["Message"] == "cancelled", ended
        assert cancelled is not None and cancelled["Code"] == 0, cancelled
        time.sleep(0.6)  # no more of the cancelled sequence
        assert [r for r in remote.replies if r.get("Index") == calib and r.get("Type") == "Progress"
                and r.get("ExtraType") != "PreparePoses"] == []
        again = remote.send("CalibrateMotion", Operation="Cancel")
        assert remote.result(again)["Code"] == 9  # nothing to cancel
        # a new calibration can start at once
        calib2 = remote.send("CalibrateMotion", RunModel="Auto")
        assert remote.wait(lambda r: r.get("Index") == calib2 and r.get("ExtraType") == "PreparePoses")
    finally:
        remote.close()
        stop(server)


def rss_kb(pid):
    for line in open("/proc/%d/status" % pid):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return 0


def test_calibrate_cancel_pairs_keep_serve_in_bounded_memory():
    # A long step keeps every queued calibration message waiting: any that a Cancel leaves behind
    # would stay.
    server, port = start_server("serve", "--tcp", "0", "--calibration-step", "60000")
    sock = socket.create_connection(("127.0.0.1", port), timeout=TIMEOUT)
    received = []

    def drain():  # reads the replies (and frames) as fast as they come, so none pile up in serve
        while True:
            try:
                chunk = sock.recv(1 << 20)
            except OSError:
                break
            if not chunk:
                break
            received.append(len(chunk))

    reader = threading.Thread(target=drain, daemon=True)
    reader.start()
    try:
        time.sleep(0.3)
        before = rss_kb(server.pid)
        pairs, end = 0, time.monotonic() + 4
        batch = b"".join(message(dict(Type="Command", Command="CalibrateMotion", Index=i, TimeStamp=0,
                                      **({"Operation": "Cancel"} if i % 2 else {"RunModel": "Auto"})))
                         for i in range(2, 402))
        while time.monotonic() < end:
            sock.sendall(batch)
            pairs += 200
            time.sleep(0.002)
        time.sleep(0.5)
        after = rss_kb(server.pid)
        alive = server.poll() is None
    finally:
        sock.close()
        stop(server)
    print("\n%d Calibrate/Cancel pairs in 4 s: serve RSS %.1f MB -> %.1f MB" % (pairs, before / 1024, after / 1024))
    assert alive
    assert after - before < 8 * 1024, (before, after)


# --- found on the way: an overloaded serve starved its sockets ---------------------------------------

def test_a_serve_behind_schedule_still_accepts_clients_and_answers_commands():
    # 64 avatars of BVH and Calc at 10 kHz: more than any machine generates, so serve is always
    # behind schedule. It used to send batches only, never accepting a client or reading a command.
    server, port = start_server("serve", "--tcp", "0", "--rate", "10000", "--avatars", "64", "--kind", "bvh+calc")
    try:
        time.sleep(0.5)
        t0 = time.monotonic()
        remote = Remote(port)
        result = remote.result(remote.send("ZeroPosition"), 5)
        answered = time.monotonic() - t0
        remote.close()
    finally:
        stop(server)
    print("\nserve behind schedule: a new client's ZeroPosition answered after %.3f s" % answered)
    assert result is not None and result["Code"] == 0, result
