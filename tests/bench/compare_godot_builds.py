#!/usr/bin/env python3
"""Two checkouts' GDExtension on the Godot main-thread benchmark, in one run: did a change cost time?

    tests/bench/compare_godot_builds.py [--rounds N] A B

A and B are repository checkouts whose `scons godot target=template_debug` (and `scons tests`, for
the allocation counter) have run, e.g. a worktree of the previous release and this one. Each round
runs A's and then B's tests/godot/tests/test_bench_main_thread.gd through its own tests/godot/run.sh
(headless Godot, `godot` on PATH or $GODOT), alternately, so that a load change on the machine hits
both. Per rig count (1, 8, 32) it prints the median over the rounds of the main-thread µs per driven
skeleton, of the modifier's own pass, and of the heap allocations per render frame, and the ratio
B/A (above 1: B is slower). Informational: nothing is asserted.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys

LINE = re.compile(
    r"(\d+) rigs: .*-> ([\d.]+) µs per driven skeleton, of which the modifier's own pass ([\d.]+) µs;"
    r" ([\d.]+) decodes/frame \(([\d.]+) on the main thread\), ([\d.]+) retargets/frame")
ALLOCS = re.compile(r"heap allocations per render frame: main thread (-?[\d.]+)")


def run(checkout):
    summary = subprocess.run(["bash", os.path.join(checkout, "tests", "godot", "run.sh"), "test_bench_main_thread"],
                             capture_output=True, text=True, timeout=1800).stdout
    # run.sh prints the verdicts; the test's own output is in its log.
    log = os.path.join(checkout, "build", "test-logs", "godot", "test_bench_main_thread.log")
    out = open(log, encoding="utf-8", errors="replace").read() if os.path.isfile(log) else summary
    figures = {}
    rigs = None
    for line in out.splitlines():
        m = LINE.search(line)
        if m:
            rigs = int(m.group(1))
            figures[rigs] = {"skeleton_us": float(m.group(2)), "modifier_us": float(m.group(3)),
                             "main_thread_decodes": float(m.group(5)), "receive_thread_retargets": float(m.group(6))}
            continue
        a = ALLOCS.search(line)
        if a and rigs is not None:
            figures[rigs]["allocs"] = float(a.group(1))
    if not figures:
        sys.exit("compare_godot_builds: no figures from %s:\n%s" % (checkout, out[-2000:]))
    return figures


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--rounds", type=int, default=3)
    opt = ap.parse_args()
    runs = {"A": [], "B": []}
    for _ in range(opt.rounds):
        runs["A"].append(run(opt.a))
        runs["B"].append(run(opt.b))
    print("A = %s\nB = %s\n%d rounds, alternating; medians" % (opt.a, opt.b, opt.rounds))
    print("%5s %-26s %10s %10s %7s" % ("rigs", "figure", "A", "B", "B/A"))
    for rigs in sorted(runs["A"][0]):
        for key in ("skeleton_us", "modifier_us", "allocs", "main_thread_decodes", "receive_thread_retargets"):
            values = {k: [r[rigs][key] for r in v if key in r.get(rigs, {})] for k, v in runs.items()}
            if not values["A"] or not values["B"]:
                continue
            a, b = statistics.median(values["A"]), statistics.median(values["B"])
            ratio = "%7.3f" % (b / a) if a > 0 else "%7s" % "-"
            print("%5d %-26s %10.2f %10.2f %s" % (rigs, key, a, b, ratio))


if __name__ == "__main__":
    main()
