#!/usr/bin/env python3
"""Baseline: decode the benchmark's frames in Python with `struct`, the seed tutorial's approach
(a recv()-style byte buffer, a 64-byte header, then the floats), and compare with our framer +
decoder as measured by `axis-mocap bench --only protocol`. Prints one JSON line:

  {"name":"python_struct_decode","frames":{"bvh_1480B":{...},"calc_5020B":{...}},...}

where each entry has python_ns_per_op, axis_ns_per_op and speedup (target: >= 30x).
Usage: struct_decode.py [--cli bin/axis-mocap] [--quick]
"""
import argparse
import json
import os
import struct
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

BVH_HEADER = struct.Struct("<H4sHBBI32sIIIIH")
CALC_HEADER = struct.Struct("<H4sII32sIIIIH")


def bvh_frame():
    """The same frame as src/cli/bench_protocol.cpp: 59 joints with displacement (354 floats)."""
    values = []
    for j in range(59):
        values += [1.0 + j, 2.0, 3.0] + [float((j * 7 + k * 13) % 90) - 45.0 for k in range(3)]
    header = BVH_HEADER.pack(0xDDFF, bytes([1, 0, 1, 1]), 354, 1, 0, 0, b"chr00".ljust(32, b"\0"), 0, 0, 0, 0,
                             0xEEFF)
    return header + struct.pack("<354f", *values)


def calc_frame():
    body = bytes(84 * 59)
    header = CALC_HEADER.pack(0xDCCF, bytes([0, 0, 0, 2]), len(body), 0, bytes(32), 0, 1, 0xFE, 0, 0xECCF)
    return header + body


class StructDecoder:
    """Buffer the bytes, find whole frames by their header, unpack header and payload with struct."""

    def __init__(self):
        self.buf = b""
        self.bvh_values = {}
        self.calc_cache = {}

    def feed(self, data):
        self.buf += data
        frames = []
        while len(self.buf) >= 64:
            token = self.buf[0] | self.buf[1] << 8
            if token == 0xDDFF:
                (_, version, count, with_disp, with_ref, avatar_index, name, frame_index, r50, r54, r58,
                 token2) = BVH_HEADER.unpack_from(self.buf)
                if token2 != 0xEEFF:
                    self.buf = self.buf[1:]
                    continue
                size = 64 + 4 * count
                if len(self.buf) < size:
                    break
                unpack = self.bvh_values.get(count)
                if unpack is None:
                    unpack = self.bvh_values[count] = struct.Struct("<%df" % count).unpack_from
                values = unpack(self.buf, 64)
                frames.append({"kind": "bvh", "version": version[::-1], "avatar_index": avatar_index,
                               "avatar_name": name.split(b"\0", 1)[0].decode("utf-8", "replace"),
                               "frame_index": frame_index, "with_disp": with_disp, "with_ref": with_ref,
                               "values": values})
                self.buf = self.buf[size:]
            elif token == 0xDCCF:
                (_, version, data_size, avatar_index, name, frame_index, category, mask, reserved,
                 token2) = CALC_HEADER.unpack_from(self.buf)
                size = 64 + data_size
                if len(self.buf) < size:
                    break
                # 21 words per body part for mask 0xFE: 20 floats, then the lost flag (u32).
                block = struct.Struct("<4f3f3f3f3f4fI")
                parts = [block.unpack_from(self.buf, 64 + 84 * i) for i in range(data_size // 84)]
                frames.append({"kind": "calc", "avatar_index": avatar_index, "frame_index": frame_index,
                               "mask": mask, "bones": parts})
                self.buf = self.buf[size:]
            else:
                self.buf = self.buf[1:]
        return frames


def python_ns_per_frame(frame, seconds):
    dec = StructDecoder()
    n = 64
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            dec.feed(frame)
        dt = time.perf_counter() - t0
        if dt >= seconds:
            break
        n *= 2
    best = dt / n
    for _ in range(2):
        t0 = time.perf_counter()
        for _ in range(n):
            dec.feed(frame)
        best = min(best, (time.perf_counter() - t0) / n)
    assert len(dec.feed(frame)) == 1
    return best * 1e9


def axis_numbers(cli, quick):
    args = [cli, "bench", "--only", "protocol"] + (["--quick"] if quick else [])
    out = subprocess.run(args, capture_output=True, text=True, timeout=300, check=True).stdout
    results = {}
    for line in out.splitlines():
        line = line.strip()
        if line.startswith("{"):
            r = json.loads(line)
            results[r["name"]] = r["ns_per_op"]
    return results


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", default=os.path.join(ROOT, "bin", "axis-mocap"))
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    seconds = 0.05 if args.quick else 0.3
    cases = {
        "bvh_1480B": (bvh_frame(), "protocol.framer_decode_bvh_1480B"),
        "calc_5020B": (calc_frame(), "protocol.framer_decode_calc_5020B"),
    }
    try:
        ours = axis_numbers(args.cli, args.quick)
        error = None
    except (OSError, subprocess.SubprocessError) as e:
        ours, error = {}, str(e)
    report = {"name": "python_struct_decode", "python": sys.version.split()[0], "target_speedup": 30, "frames": {}}
    for key, (frame, bench_name) in cases.items():
        py = python_ns_per_frame(frame, seconds)
        ax = ours.get(bench_name)
        report["frames"][key] = {"python_ns_per_op": round(py, 1), "axis_ns_per_op": ax,
                                 "speedup": round(py / ax, 1) if ax else None}
    if error:
        report["error"] = error
    print(json.dumps(report))
    return 0 if not error else 1


if __name__ == "__main__":
    sys.exit(main())
