#!/usr/bin/env bash
# Headless Godot tests of the axis_mocap GDExtension.
#
# Convention (also in README.md): every tests/godot/tests/test_*.gd
#   - starts with `extends "res://test_case.gd"` (tests/godot/project/test_case.gd: check(),
#     check_eq(), check_near(), check_rotation(), skip(), wait_frames(), wait_until(), ...);
#   - has one or more `func test_*()` methods (they may await); each runs on a fresh instance,
#     a Node under the SceneTree root, freed afterwards;
#   - fails by calling check*() with a false condition, or by raising a SCRIPT ERROR.
# Each file runs in its own Godot process (--headless --path tests/godot/project, hard timeout
# GODOT_TEST_TIMEOUT seconds, default 120). Before the run, tools/install_addon.py copies the
# addon (with the built bin/) into tests/godot/project/addons/ and demo_project/addons/, and the
# tests into tests/godot/project/tests/ (copies, gitignored: the repository holds no symlinks).
#
# Uses $GODOT, else `godot` on PATH. It builds nothing: when godot-cpp, a Godot binary or the
# built library is missing it prints one "SKIPPED: <reason>" line and exits 0. Otherwise the last
# line is "N passed, N failed, N skipped" and the exit code is non-zero on any failure.
#   tests/godot/run.sh [test_file_name_filter]
set -u
cd "$(dirname "$0")"
here=$(pwd)
repo=$(cd ../.. && pwd)
timeout_s=${GODOT_TEST_TIMEOUT:-120}

skip() { echo "SKIPPED: $*"; exit 0; }

[ -f "$repo/godot-cpp/SConstruct" ] || skip "godot-cpp/ is not checked out"
godot=${GODOT:-godot}
# GODOT may be a path or a command name on PATH.
godot=$(command -v "$godot" || true)
[ -n "$godot" ] && [ -x "$godot" ] || skip "no Godot binary (set GODOT=/path/to/godot 4.4+)"
version=$("$godot" --headless --version 2>/dev/null | tail -n 1)
case "$version" in
    4.[4-9]* | 4.[1-9][0-9]* | [5-9].*) ;;
    *) skip "$godot is not Godot 4.4+ (version: ${version:-unknown})" ;;
esac
lib=$(ls "$repo"/addons/axis_mocap/bin/libaxis_mocap.linux.template_debug.*.so 2>/dev/null | head -n 1)
[ -n "$lib" ] || skip "addons/axis_mocap/bin/libaxis_mocap.linux.template_debug.*.so is not built (scons godot target=template_debug)"

# Fresh copies of the addon and the tests, and .godot/extension_list.cfg (running a project, not
# the editor, loads only the extensions listed there), so edits need no rebuild to be tested.
python3 "$repo/tools/install_addon.py" || { echo "FAIL: tools/install_addon.py"; exit 1; }

log_dir=$repo/build/test-logs/godot
mkdir -p "$log_dir"
# The imported test models (project/rigs/*.glb, see tests/godot/rigs/make_rigs.py) need the editor's
# import pass before a test can load them; it only reimports what changed.
timeout -k 10 "$timeout_s" "$godot" --headless --import --path project >"$log_dir/import.log" 2>&1 ||
    echo "WARNING: the import pass failed (see $log_dir/import.log); tests of imported rigs will skip"
echo "Godot $version; library $(basename "$lib")"
passed=0 failed=0 skipped=0
alloc_counter=$repo/build/release/tests/godot/libaxis_alloc_counter.so
for file in tests/test_*.gd; do
    name=$(basename "$file" .gd)
    if [ $# -gt 0 ] && [[ "$name" != *"$1"* ]]; then
        continue
    fi
    log=$log_dir/$name.log
    # Benchmarks count heap allocations through tests/godot/alloc_counter (built by `scons tests`);
    # without it they print that allocations were not counted.
    preload=()
    if [[ "$name" == test_bench_* ]] && [ -f "$alloc_counter" ]; then
        preload=(env LD_PRELOAD="$alloc_counter" AXIS_ALLOC_COUNTER="$log_dir/$name.allocations")
    fi
    timeout -k 10 "$timeout_s" ${preload[@]+"${preload[@]}"} "$godot" --headless --path project -s res://runner.gd -- "res://tests/$name.gd" >"$log" 2>&1
    rc=$?
    # A Windows Godot (GODOT may be a wrapper running it under Wine) writes CRLF lines.
    tr -d '\r' <"$log" >"$log.tmp" && mv "$log.tmp" "$log"
    grep -E '^(PASS|FAIL|SKIP|    - |    \()' "$log"
    result=$(grep -a '^RESULT ' "$log" | tail -n 1)
    if [ -z "$result" ]; then
        if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
            echo "FAIL $name: timed out after ${timeout_s}s"
        else
            echo "FAIL $name: Godot exited $rc without a result"
        fi
        tail -n 20 "$log" | sed 's/^/    | /'
        failed=$((failed + 1))
        continue
    fi
    read -r _ p f s <<<"$result"
    passed=$((passed + p))
    failed=$((failed + f))
    skipped=$((skipped + s))
    if grep -q 'SCRIPT ERROR' "$log"; then
        echo "FAIL $name: script errors"
        grep -A2 'SCRIPT ERROR' "$log" | head -n 20 | sed 's/^/    | /'
        failed=$((failed + 1))
    fi
done
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" = 0 ]
