#!/usr/bin/env python3
"""Two builds of the CLI on the same benchmarks, in one run: does a toolchain make us slower?

    tests/bench/compare_builds.py [--rounds N] [--quick] [--groups protocol,retarget] A B

A and B are axis-mocap programs (default: the development build bin/axis-mocap and the release
build build/zig-linux-x86_64/cli/axis-mocap). `bench --only GROUP` runs alternately A, B, A, B ...
(so a load change on the machine hits both), and each benchmark's median ns/op is compared:
ratio = B / A (above 1: B is slower). Groups: protocol (decoding, the receive thread's work) and
retarget (the per-frame work on Godot's main thread). Informational: nothing is asserted.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(cli, group, quick):
    args = [cli, "bench", "--only", group] + (["--quick"] if quick else [])
    out = subprocess.run(args, capture_output=True, text=True, timeout=1800, check=True).stdout
    return {r["name"]: r["ns_per_op"] for r in map(json.loads, filter(None, out.splitlines()))}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a", nargs="?", default=os.path.join(ROOT, "bin", "axis-mocap"))
    ap.add_argument("b", nargs="?", default=os.path.join(ROOT, "build", "zig-linux-x86_64", "cli", "axis-mocap"))
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--groups", default="protocol,retarget")
    opt = ap.parse_args()
    for cli in (opt.a, opt.b):
        if not os.path.isfile(cli):
            sys.exit("compare_builds: %s is not built" % cli)
    print("A = %s\nB = %s\n%d rounds, alternating" % (os.path.relpath(opt.a, ROOT), os.path.relpath(opt.b, ROOT), opt.rounds))
    print("%-45s %12s %12s %7s" % ("benchmark", "A ns/op", "B ns/op", "B/A"))
    ratios = []
    for group in opt.groups.split(","):
        samples = {opt.a: {}, opt.b: {}}
        for _ in range(opt.rounds):
            for cli in (opt.a, opt.b):
                for name, ns in run(cli, group, opt.quick).items():
                    samples[cli].setdefault(name, []).append(ns)
        for name in samples[opt.a]:
            if name not in samples[opt.b]:
                continue
            a = statistics.median(samples[opt.a][name])
            b = statistics.median(samples[opt.b][name])
            if a > 0:
                ratios.append(b / a)
                print("%-45s %12.1f %12.1f %7.3f" % (group + ":" + name.split(".")[-1], a, b, b / a))
    if ratios:
        print("geometric mean B/A: %.3f over %d benchmarks" % (statistics.geometric_mean(ratios), len(ratios)))


if __name__ == "__main__":
    main()
