"""End-to-end tests of `axis-mocap decode`: byte streams built here with Python's struct module
(independently of the C++ encoders), decoded by the CLI, checked against the JSON contract in
docs/cli.md."""
import json
import os
import random
import struct
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("AXIS_MOCAP_CLI") or os.path.join(ROOT, "bin", "axis-mocap")


def f32(x):
    """x rounded to float32, as a Python float."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def name_field(name):
    raw = name.encode("utf-8")
    assert len(raw) <= 32
    return raw.ljust(32, b"\0")


def bvh_frame(values, with_disp, with_ref, avatar_index=0, name="chr00", frame_index=2, version=(1, 1, 0, 1),
              raw50=1, raw54=0, raw58=0):
    major, minor, rev, build = version
    header = struct.pack("<H4BHBBI32sIIIIH", 0xDDFF, build, rev, minor, major, len(values), with_disp, with_ref,
                         avatar_index, name_field(name), frame_index, raw50, raw54, raw58, 0xEEFF)
    assert len(header) == 64
    return header + struct.pack("<%df" % len(values), *values)


def bvh_frame_gen_a(values, with_disp, with_ref, avatar_index, name, frame_index):
    header = struct.pack("<H4BIiiI32sIIH", 0xDDFF, 3, 0, 0, 1, len(values), with_disp, with_ref, avatar_index,
                         name_field(name), 0, frame_index, 0xEEFF)
    assert len(header) == 64
    return header + struct.pack("<%df" % len(values), *values)


CALC_FIELDS = [  # (bit, key, word count, is_int)
    (0x02, "sensor_quat", 4, False),
    (0x04, "gyro", 3, False),
    (0x08, "accel", 3, False),
    (0x10, "velocity", 3, False),
    (0x20, "position", 3, False),
    (0x40, "bone_quat", 4, False),
    (0x80, "lost", 1, True),
]


def calc_frame(parts, mask, avatar_index=0, name="chr00", frame_index=6):
    """parts: list of dicts key -> list of floats (or int for lost)."""
    body = b""
    for part in parts:
        for bit, key, n, is_int in CALC_FIELDS:
            if mask & bit:
                body += struct.pack("<I", part[key]) if is_int else struct.pack("<%df" % n, *part[key])
    header = struct.pack("<H4BII32sIIIIH", 0xDCCF, 0, 0, 0, 2, len(body), avatar_index, name_field(name),
                         frame_index, 1, mask, 0, 0xECCF)
    assert len(header) == 64
    return header + body


def legacy_calc_frame(bones, extra, avatar_index=0, name="Avatar00", frame_index=9):
    floats = []
    for b in bones:
        floats += b["position"] + b["velocity"] + b["quat"] + b["accel"] + b["gyro"]
    floats += extra
    header = struct.pack("<H4BII32sIIIIH", 0x88FF, 3, 0, 0, 1, len(floats), avatar_index, name_field(name),
                         frame_index, 0, 0, 0, 0x99FF)
    return header + struct.pack("<%df" % len(floats), *floats)


def command_pack_old():
    return struct.pack("<H60sH", 0xAAFF, b"\x05" * 60, 0xBBFF)


def command_pack_new(payload):
    return struct.pack("<HHHIIH", 0xAAFF, 1, 1001, len(payload), 0, 0xBBFF) + payload


def random_values(rng, n):
    return [f32(rng.uniform(-180, 180)) for _ in range(n)]


def run(data, *args):
    if not os.access(CLI, os.X_OK):
        pytest.fail("bin/axis-mocap is not built (scons -Q -j2 tests)")
    return subprocess.run([CLI, "decode", *args], input=data, capture_output=True, timeout=60)


def decode_bytes(data, tmp_path):
    path = tmp_path / "capture.bin"
    path.write_bytes(data)
    proc = run(b"", str(path))
    assert proc.returncode == 0, proc.stderr.decode()
    lines = proc.stdout.decode("utf-8").splitlines()
    return [json.loads(line) for line in lines], proc.stderr.decode()


SEED_PAYLOAD = bytes.fromhex("01df92bf6d2fc1425767e2405bfe27434ac533c3c2d53343"
                             "000030c100a962350000c83202d44540403c8e3f553c25c0")


def test_seed_frame_numbers(tmp_path):
    header = bytes.fromhex("ffdd01000101620101 0000000000".replace(" ", ""))
    header += b"chr00" + b"\0" * 27 + bytes.fromhex("02000000010000000000000000000000ffee")
    payload = SEED_PAYLOAD + struct.pack("<342f", *([0.0] * 342))
    frames, _ = decode_bytes(header + payload, tmp_path)
    assert len(frames) == 1
    f = frames[0]
    assert f["kind"] == "bvh"
    assert f["version"] == "1.1.0.1"
    assert f["data_count"] == 354
    assert f["with_disp"] is True and f["with_ref"] is False
    assert f["avatar_index"] == 0 and f["avatar_name"] == "chr00"
    assert f["frame_index"] == 2
    assert "timecode" not in f
    assert f32(f["values"][0]) == -1.1474305391311646
    assert f["values"][6] == -11.0
    assert len(f["values"]) == 354


@pytest.mark.parametrize("with_disp,with_ref,count", [(0, 0, 180), (0, 1, 186), (1, 0, 354), (1, 1, 360)])
def test_bvh_layouts_values_round_trip_exactly(tmp_path, with_disp, with_ref, count):
    rng = random.Random(count)
    values = random_values(rng, count)
    values[3] = f32(1e-38)
    values[4] = f32(-3.3e38)
    values[5] = f32(0.1)
    frames, _ = decode_bytes(bvh_frame(values, with_disp, with_ref, 1, "chr01", 77), tmp_path)
    f = frames[0]
    assert f["data_count"] == count
    assert f["with_disp"] is bool(with_disp) and f["with_ref"] is bool(with_ref)
    assert [f32(v) for v in f["values"]] == values
    assert f["frame_index"] == 77


def test_exact_keys_and_order_for_every_kind(tmp_path):
    rng = random.Random(1)
    timecode = 23 | 58 << 10 | 59 << 16 | 13 << 22 | 5 << 27
    parts = [{"sensor_quat": random_values(rng, 4), "gyro": random_values(rng, 3), "accel": random_values(rng, 3),
              "velocity": random_values(rng, 3), "position": random_values(rng, 3),
              "bone_quat": random_values(rng, 4), "lost": i % 2} for i in range(59)]
    bones = [{"position": random_values(rng, 3), "velocity": random_values(rng, 3), "quat": random_values(rng, 4),
              "accel": random_values(rng, 3), "gyro": random_values(rng, 3)} for _ in range(59)]
    string_values = random_values(rng, 180)
    text = ("3 Avatar03 " + " ".join("%.9g" % v for v in string_values) + " ||\r\n").encode()
    stream = (bvh_frame(random_values(rng, 354), 1, 0, raw54=timecode) + calc_frame(parts, 0xFE)
              + legacy_calc_frame(bones, [1.0, 0.0]) + text)
    frames, _ = decode_bytes(stream, tmp_path)
    assert [f["kind"] for f in frames] == ["bvh", "calc", "calc_legacy", "bvh_string"]
    bvh, calc, legacy, string = frames
    assert list(bvh) == ["kind", "avatar_index", "avatar_name", "version", "frame_index", "timecode", "with_disp",
                         "with_ref", "data_count", "values"]
    assert bvh["timecode"] == {"hour": 13, "minute": 59, "second": 58, "frame": 23, "rate_code": 5}
    assert list(calc) == ["kind", "avatar_index", "avatar_name", "version", "frame_index", "category", "mask",
                          "bones"]
    assert calc["version"] == "2.0.0.0" and calc["mask"] == 0xFE and calc["category"] == 1
    assert len(calc["bones"]) == 59
    for got, want in zip(calc["bones"], parts):
        assert list(got) == ["sensor_quat", "gyro", "accel", "velocity", "position", "bone_quat", "lost"]
        for key in want:
            assert (got[key] == want[key]) if key == "lost" else ([f32(v) for v in got[key]] == want[key])
    assert list(legacy) == ["kind", "avatar_index", "avatar_name", "version", "frame_index", "bones", "extra"]
    assert legacy["version"] == "1.0.0.3"
    for got, want in zip(legacy["bones"], bones):
        assert list(got) == ["position", "velocity", "quat", "accel", "gyro"]
        assert {k: [f32(v) for v in got[k]] for k in got} == want
    assert legacy["extra"] == [1.0, 0.0]
    assert list(string) == ["kind", "avatar_index", "avatar_name", "with_disp", "with_ref", "data_count", "values"]
    assert string["avatar_index"] == 3 and string["avatar_name"] == "Avatar03"
    assert [f32(v) for v in string["values"]] == string_values
    assert string["with_disp"] is False and string["data_count"] == 180


@pytest.mark.parametrize("mask", [0x80, 0x42, 0x06, 0x38, 0xFE, 0x30])
def test_calc_bones_hold_only_present_fields(tmp_path, mask):
    rng = random.Random(mask)
    parts = [{"sensor_quat": random_values(rng, 4), "gyro": random_values(rng, 3), "accel": random_values(rng, 3),
              "velocity": random_values(rng, 3), "position": random_values(rng, 3),
              "bone_quat": random_values(rng, 4), "lost": 1} for _ in range(21)]
    frames, _ = decode_bytes(calc_frame(parts, mask), tmp_path)
    expect_keys = [key for bit, key, _, _ in CALC_FIELDS if mask & bit]
    assert frames[0]["mask"] == mask
    assert len(frames[0]["bones"]) == 21
    for got, want in zip(frames[0]["bones"], parts):
        assert list(got) == expect_keys
        for key in expect_keys:
            assert (got[key] == want[key]) if key == "lost" else ([f32(v) for v in got[key]] == want[key])


def test_generation_a_header(tmp_path):
    rng = random.Random(5)
    values = random_values(rng, 180)
    frames, _ = decode_bytes(bvh_frame_gen_a(values, 0, 0, 4, "Avatar04", 321), tmp_path)
    f = frames[0]
    assert f["version"] == "1.0.0.3" and f["avatar_index"] == 4 and f["avatar_name"] == "Avatar04"
    assert f["frame_index"] == 321 and f["data_count"] == 180
    assert [f32(v) for v in f["values"]] == values


def test_generation_c_trailing_sections_are_skipped_with_the_frame(tmp_path):
    rng = random.Random(6)
    values = random_values(rng, 354)
    frame = bvh_frame(values, 1, 0, version=(2, 1, 0, 4), raw58=0x40000000)
    frame += struct.pack("<I", 2) + b"\xff\xdd" * 44 + struct.pack("<I", 1) + b"\xcf" * 128
    frame += struct.pack("<I", 3) + b"\x00" * 12
    following = bvh_frame(values, 1, 0, avatar_index=1)
    frames, err = decode_bytes(frame + following, tmp_path)
    assert [f["avatar_index"] for f in frames] == [0, 1]
    assert frames[0]["version"] == "2.1.0.4"
    assert "0 bytes skipped" in err


def test_multiple_avatars_garbage_commands_and_names(tmp_path):
    rng = random.Random(7)
    full = "ABCDEFGHIJKLMNOPQRSTUVWXYZ012345"
    names = ["演员一", full, "chr02"]
    stream = b"\x17garbage at the start"
    expect = []
    for i in range(5):
        for idx, name in enumerate(names):
            values = random_values(rng, 180)
            stream += bvh_frame(values, 0, 0, idx, name, i)
            expect.append((idx, name, i, values))
        # (A payload holding a frame token would be resynchronised on instead: see test_framer.)
        stream += command_pack_old() if i % 2 else command_pack_new(b"\x01\xdd" * 20)
        stream += b"\xff\xee junk \x00\x01"
    # A frame with a broken token2, then DataCount 65535, then a truncated tail.
    broken = bytearray(bvh_frame(random_values(rng, 180), 0, 0))
    broken[63] = 0
    huge = bytearray(bvh_frame(random_values(rng, 180), 0, 0))
    huge[6:8] = b"\xff\xff"
    stream += bytes(broken) + bytes(huge[:64])
    values = random_values(rng, 180)
    stream += bvh_frame(values, 0, 0, 9, "last", 99)
    expect.append((9, "last", 99, values))
    stream += bvh_frame(values, 0, 0, 9, "last", 100)[:500]
    frames, err = decode_bytes(stream, tmp_path)
    got = [(f["avatar_index"], f["avatar_name"], f["frame_index"], [f32(v) for v in f["values"]]) for f in frames]
    assert got == expect
    assert "5 command packets" in err
    assert "500 bytes incomplete at end" in err
    assert "0 bytes skipped" not in err


def test_stdin_and_unreadable_file(tmp_path):
    data = bvh_frame(random_values(random.Random(8), 354), 1, 0)
    proc = run(data + data, "-")
    assert proc.returncode == 0
    assert len(proc.stdout.decode().splitlines()) == 2
    assert "2 frames" in proc.stderr.decode()
    proc = run(b"", str(tmp_path / "does-not-exist.bin"))
    assert proc.returncode != 0
    assert "cannot open" in proc.stderr.decode()
    assert proc.stdout == b""
    proc = run(b"", str(tmp_path))  # a directory cannot be read as a capture
    assert proc.returncode != 0


def test_values_print_with_9_significant_digits(tmp_path):
    values = [f32(1 / 3), f32(-1.1474305391311646), f32(123456.789)] + [0.0] * 177
    proc = run(bvh_frame(values, 0, 0), "-")
    line = proc.stdout.decode()
    assert '"values":[0.333333343,-1.14743054,123456.789,0,' in line
