#!/usr/bin/env python3
"""Writes the libFuzzer seed corpora under tests/fuzz/seeds/ (small real frames of every kind)."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def name32(s):
    return s.encode("utf-8").ljust(32, b"\0")


def bvh(n, disp, ref, version=(1, 1, 0, 1), name="chr00", raw58=0):
    major, minor, rev, build = version
    h = struct.pack("<H4BHBBI32sIIIIH", 0xDDFF, build, rev, minor, major, n, disp, ref, 0, name32(name), 2, 1, 0,
                    raw58, 0xEEFF)
    return h + struct.pack("<%df" % n, *[float(i % 90) - 45 for i in range(n)])


def bvh_gen_a(n):
    h = struct.pack("<H4BIiiI32sIIH", 0xDDFF, 3, 0, 0, 1, n, 0, 0, 1, name32("Avatar01"), 0, 5, 0xEEFF)
    return h + struct.pack("<%df" % n, *([0.5] * n))


def calc(mask, parts):
    sizes = {0x01: 4, 0x02: 16, 0x04: 12, 0x08: 12, 0x10: 12, 0x20: 12, 0x40: 16, 0x80: 4}
    block = sum(v for k, v in sizes.items() if mask & k)
    body = bytes((i * 7) & 0xFF for i in range(block * parts))
    return struct.pack("<H4BII32sIIIIH", 0xDCCF, 0, 0, 0, 2, len(body), 0, name32("演员一"), 6, 1, mask, 0,
                       0xECCF) + body


def legacy(bones):
    n = bones * 16 + 2
    return struct.pack("<H4BII32sIIIIH", 0x88FF, 3, 0, 0, 1, n, 0, name32("Avatar00"), 9, 0, 0, 0,
                       0x99FF) + struct.pack("<%df" % n, *([0.25] * n))


def string(n):
    return ("0 Avatar00 " + " ".join("%.9g" % (i * 0.5) for i in range(n)) + " ||\r\n").encode()


def command_old():
    return struct.pack("<H60sH", 0xAAFF, b"\0" * 60, 0xBBFF)


def command_new(k):
    return struct.pack("<HHHIIH", 0xAAFF, 1, 1001, k, 0, 0xBBFF) + b"\x01" * k


def remote(text):
    body = text.encode()
    return struct.pack("<HHI", 0xD4DF, 0x004A, len(body)) + body + struct.pack("<H", 0xE4DF)


def gen_c():
    f = bvh(354, 1, 0, version=(2, 1, 0, 4), raw58=0x40000000)
    return f + struct.pack("<I", 1) + b"\0" * 44 + struct.pack("<I", 1) + b"\0" * 128 + struct.pack("<I", 2) + b"\0" * 8


SEEDS = {
    "bvh_354": bvh(354, 1, 0),
    "bvh_180": bvh(180, 0, 0),
    "bvh_186_360": bvh(186, 0, 1) + bvh(360, 1, 1),
    "bvh_gen_a": bvh_gen_a(180),
    "bvh_gen_c": gen_c(),
    "calc_fe": calc(0xFE, 59),
    "calc_subset": calc(0x42, 3) + calc(0x81, 2),
    "legacy_calc": legacy(21),
    "string": string(180),
    "mixed": b"junk" + command_old() + bvh(180, 0, 0)[:700] + bvh(180, 0, 0) + command_new(8) + string(6)
    + calc(0x80, 4) + legacy(1)[:90],
    # Remote-control messages and implausible command sizes around frames.
    "commands": remote('{"Type":"Response","Command":"ZeroPosition","Index":7}') + bvh(180, 0, 0)
    + struct.pack("<HHHIIH", 0xAAFF, 1, 1001, 1 << 20, 0, 0xBBFF) + bvh(180, 0, 0)
    + struct.pack("<HHI", 0xD4DF, 0x004A, 1 << 20) + string(4),
    # Runs that keep many string candidates alive: over the value limit, then a bar.
    "value_run": b"1 a " * 500 + b"||" + b"12 nan 3 " * 20 + b"1234567890123" + b" " * 300 + b"x 1 ||",
    # Every platform's NaN / infinity spelling and hexadecimal floats, then a frame whose bad token
    # must not lend its tail to a phantom frame ("500000 7up ..."), then a good one.
    "nan_spellings": b"0 chr00 -nan(ind) 1.#QNAN -1.#IND 1.#INF -1.#INF00 1.#SNAN nan(snan) 0x1p3 -0X1.8P+1 "
    b"infinity -inf NaN 1e-400 1e400 ||\r\n0 chr00 1.5 500000 7up 2.5 ||\r\n" + string(6),
}

for target in ("fuzz_framer", "fuzz_decoders"):
    d = os.path.join(HERE, "seeds", target)
    os.makedirs(d, exist_ok=True)
    for name, data in SEEDS.items():
        with open(os.path.join(d, name + ".bin"), "wb") as f:
            f.write(data)


def crc32(data):
    import zlib
    return zlib.crc32(data) & 0xFFFFFFFF


def capture_v2(chunks):
    """chunks: (type, time_ns, ipv4, port, payload); layout in docs/capture_format.md."""
    out = b"AXMOCAP\0" + struct.pack("<HHB3sq8s", 2, 32, 0, b"", 0, b"")
    for kind, t, ip, port, payload in chunks:
        h = b"CHNK" + struct.pack("<IqIHBBI", len(payload), t, ip, port, kind, 0, crc32(payload))
        out += h + struct.pack("<I", crc32(h)) + payload
    return out


def capture_v1(chunks):
    out = b"AXMOCAP\0" + struct.pack("<HHB3sq8s", 1, 32, 1, b"", 0, b"")
    for t, ip, port, payload in chunks:
        out += b"CHNK" + struct.pack("<IqIHH", len(payload), t, ip, port, 0) + payload
    return out


CAPTURE_SEEDS = {
    "v2_tcp": capture_v2([(1, 0, 0, 0, b""), (0, 10, 0, 0, bvh(180, 0, 0)[:300]), (0, 20, 0, 0, bvh(180, 0, 0)[300:]),
                          (1, 30, 0, 0, b""), (0, 40, 0, 0, string(6))]),
    "v1_udp": capture_v1([(0, 0x7F000001, 7004, calc(0x80, 4)), (5, 0x7F000001, 7005, legacy(1)),
                          (9, 0x7F000001, 7004, b"junk")]),
}
d = os.path.join(HERE, "seeds", "fuzz_capture_reader")
os.makedirs(d, exist_ok=True)
for name, data in CAPTURE_SEEDS.items():
    with open(os.path.join(d, name + ".bin"), "wb") as f:
        f.write(data)


# fuzz_remote: remote-control messages (protocol.md §14), with garbage and a huge N.
def remote(text):
    body = text.encode("utf-8")
    return struct.pack("<HHI", 0xD4DF, 0x004A, len(body)) + body + struct.pack("<H", 0xE4DF)


REMOTE_SEEDS = {
    "zero_request": remote('{"Command":"ZeroPosition","Index":2143083897,"TimeStamp":-1644312004.9694314,'
                           '"Type":"Command"}'),
    "replies": remote('{"Type":"Response","Command":"ZeroPosition","Index":1}') + b"\0garbage"
    + remote('{"Type":"Result","Command":"ZeroPosition","Index":1,"Code":0,"Message":"","TimeStamp":1.5}'),
    "calibration": remote('{"Type":"Progress","Command":"CalibrateMotion","Index":2,"ExtraType":"PreparePoses",'
                          '"Poses":["APose","TPose"]}')
    + remote('{"Type":"Progress","Command":"CalibrateMotion","Index":2,"ExtraType":"PoseCollect","Pose":"APose",'
             '"Progress":50}'),
    "notify": b'{"Type":"Notify","RecordStarted":{"TakeDir":"D:/t","TakeName":"\\u6f14\\ud83d\\ude00","Suffix":"raw"}}',
    # Out-of-range numbers (valid JSON), a duplicate key, a lone surrogate, trailing bytes.
    "numbers_and_rejects": remote('{"Type":"Result","Command":"ZeroPosition","Index":4,"Code":0,"TimeStamp":1e-400,'
                                  '"Big":-1e999}')
    + remote('{"Type":"Result","Index":5,"Index":5}') + remote('{"Message":"\\ud800"}') + remote('{"Code":0} x'),
    "huge_n": struct.pack("<HHI", 0xD4DF, 0x004A, 0xFFFFFFFF)
    + remote('{"Type":"Result","Command":"StopRecored","Index":3,"Code":1}'),
}
d = os.path.join(HERE, "seeds", "fuzz_remote")
os.makedirs(d, exist_ok=True)
for name, data in REMOTE_SEEDS.items():
    with open(os.path.join(d, name + ".bin"), "wb") as f:
        f.write(data)


# fuzz_relay: relay rosters and pose packets (protocol.md §8); the first byte picks the sender
# (odd: the authority).
def relay_roster(avatars, disp=True):
    out = struct.pack("<BBBBfB", 0xA2, 2, 0, 2, 120.0, avatars)
    for i in range(avatars):
        name = ("chr%02d" % i).encode()
        out += struct.pack("<IB", i, len(name)) + name + bytes([1, 0, 1, 1]) + struct.pack("<BI", 1 if disp else 0, 1)
        if disp:
            out += struct.pack("<174f", *[float(k % 7) for k in range(174)])
    return out


def relay_pose(slot, ref=False):
    # 37-bit mixed-radix smallest-three codes (relay_format.h): w largest, the others near 0.
    levels = 3250
    value = 0
    for k in range(60 if ref else 59):
        a, b, c = (1625 + (k * 7) % 40 for _ in range(3))
        value |= (3 + 4 * (a + levels * (b + levels * c))) << (37 * k)
    body = value.to_bytes(((60 if ref else 59) * 37 + 7) // 8, "little")
    return struct.pack("<BBII", 0xA3, slot | (0x80 if ref else 0), 1234, 0) + b"\x10\x00\x00" * (6 if ref else 3) + body


RELAY_SEEDS = {
    "roster": b"\x01" + relay_roster(2),
    "roster_no_disp": b"\x01" + relay_roster(3, disp=False),
    "pose": b"\x01" + relay_pose(0),
    "pose_ref": b"\x03" + relay_pose(1, ref=True),
    "spoofed": b"\x02" + relay_pose(0),
    "datagram": b"\x01" + relay_pose(0) + relay_pose(1) + relay_pose(2, ref=True) + relay_pose(3),
}
d = os.path.join(HERE, "seeds", "fuzz_relay")
os.makedirs(d, exist_ok=True)
for name, data in RELAY_SEEDS.items():
    with open(os.path.join(d, name + ".bin"), "wb") as f:
        f.write(data)
