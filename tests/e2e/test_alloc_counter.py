"""The Godot benchmarks' heap allocation counter (tests/godot/alloc_counter, an LD_PRELOAD library):
a single-threaded program's allocations are all the main thread's, also when a library that the
program links (libstdc++, whose start-up allocates) calls malloc before the counter's own
constructor has run."""
import os
import struct
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("AXIS_MOCAP_CLI") or os.path.join(ROOT, "bin", "axis-mocap")
COUNTER = os.path.join(ROOT, "build", "release", "tests", "godot", "libaxis_alloc_counter.so")


def counts_of(argv, tmp_path):
    path = tmp_path / "allocations"
    env = dict(os.environ, LD_PRELOAD=COUNTER, AXIS_ALLOC_COUNTER=str(path))
    subprocess.run(argv, env=env, check=True, stdout=subprocess.DEVNULL)
    return struct.unpack("<QQ", path.read_bytes()[:16])


def test_a_single_threaded_cxx_program_allocates_on_the_main_thread(tmp_path):
    if not os.path.exists(COUNTER):
        pytest.skip("the allocation counter is not built (scons tests)")
    main, others = counts_of([CLI, "--help"], tmp_path)
    assert main > 0
    assert others == 0
