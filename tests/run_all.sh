#!/usr/bin/env bash
# The project's test command (README): every suite that can run on this machine, then one
# closing line "total: N passed, N failed, N skipped". Exit code non-zero if anything failed.
#
#   FUZZ_SECONDS   seconds per libFuzzer target (default 30)
#   SKIP_SANITIZERS=1, SKIP_FUZZ=1, SKIP_GODOT=1   leave a stage out (reported as skipped)
#   GODOT          path to a Godot 4.4+ binary for tests/godot (else `godot` on PATH)
set -u
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}
FUZZ_SECONDS=${FUZZ_SECONDS:-30}
passed=0 failed=0 skipped=0
log_dir=build/test-logs
mkdir -p "$log_dir"

stage() { printf '\n=== %s (at %d s)\n' "$*" "$SECONDS"; }
skip() { echo "SKIPPED: $*"; skipped=$((skipped + 1)); }

# doctest's summary line: "[doctest] test cases: 12 | 11 passed | 1 failed | 0 skipped"
count_doctest() {
    local line p f s
    line=$(grep -a '^\[doctest\] test cases:' "$1" | tail -n 1)
    p=$(sed -n 's/.*| *\([0-9]*\) passed.*/\1/p' <<<"$line")
    f=$(sed -n 's/.*| *\([0-9]*\) failed.*/\1/p' <<<"$line")
    s=$(sed -n 's/.*| *\([0-9]*\) skipped.*/\1/p' <<<"$line") # e.g. ../shared/data absent
    if [ -z "$p" ]; then
        echo "no doctest summary in $1 (crashed?)"
        failed=$((failed + 1))
        return
    fi
    passed=$((passed + p))
    failed=$((failed + f))
    skipped=$((skipped + ${s:-0}))
}

run_unit() { # $1 = variant name, $2 = scons args
    local name=$1
    shift
    stage "unit tests ($name)"
    if ! scons -Q -j"$JOBS" "$@" tests >"$log_dir/build-$name.log" 2>&1; then
        tail -n 40 "$log_dir/build-$name.log"
        echo "FAILED: build of $name"
        failed=$((failed + 1))
        return
    fi
    local bin=build/$name/tests/unit_tests
    "$bin" --no-intro=true >"$log_dir/unit-$name.log" 2>&1
    local rc=$?
    grep -a -E 'ERROR|FATAL|SUMMARY|WARNING: ThreadSanitizer|runtime error|test cases' "$log_dir/unit-$name.log" | head -n 60
    count_doctest "$log_dir/unit-$name.log"
    if [ $rc -ne 0 ] && ! grep -q '| *[1-9][0-9]* failed' "$log_dir/unit-$name.log"; then
        echo "FAILED: $bin exited $rc"
        failed=$((failed + 1))
    fi
}

run_unit release


# pytest's closing line ("5 passed, 1 skipped in 3.2s") added to the totals.
run_pytest() { # $1 = log name, $2 = test folder or file, then any pytest options (-k ...)
    python3 -m pytest -q "$2" "${@:3}" -p no:cacheprovider -rs >"$log_dir/$1.log" 2>&1
    grep -a '^SKIPPED' "$log_dir/$1.log" | head -n 5
    tail -n 15 "$log_dir/$1.log"
    local line p f e s
    line=$(tail -n 1 "$log_dir/$1.log")
    p=$(grep -o '[0-9]* passed' <<<"$line" | grep -o '[0-9]*')
    f=$(grep -o '[0-9]* failed' <<<"$line" | grep -o '[0-9]*')
    e=$(grep -o '[0-9]* error' <<<"$line" | grep -o '[0-9]*')
    s=$(grep -o '[0-9]* skipped' <<<"$line" | grep -o '[0-9]*')
    passed=$((passed + ${p:-0}))
    failed=$((failed + ${f:-0} + ${e:-0}))
    skipped=$((skipped + ${s:-0}))
    [ -z "$p$f$e$s" ] && { echo "FAILED: pytest printed no result"; failed=$((failed + 1)); }
}

stage "version (src/core/version.h, plugin.cfg, CHANGELOG.md) and tools/ tests"
if python3 tools/check_version.py; then
    passed=$((passed + 1))
else
    failed=$((failed + 1))
fi
run_pytest tools tests/tools

stage "formatting (tools/check_format.sh: clang-format, gdformat, gdlint)"
if bash tools/check_format.sh >"$log_dir/format.log" 2>&1; then
    cat "$log_dir/format.log"
    if grep -q '^SKIPPED' "$log_dir/format.log"; then
        skipped=$((skipped + 1))
    else
        passed=$((passed + 1))
    fi
else
    head -n 40 "$log_dir/format.log"
    echo "FAILED: formatting (fix with: tools/check_format.sh --fix)"
    failed=$((failed + 1))
fi

stage "layers of src/core (tools/check_layers.py: no include runs up or sideways)"
if python3 tools/check_layers.py; then
    passed=$((passed + 1))
else
    failed=$((failed + 1))
fi

stage "CLI end-to-end tests (pytest)"
if ls tests/e2e/test_*.py >/dev/null 2>&1; then
    run_pytest e2e tests/e2e
else
    skip "no tests/e2e/test_*.py"
fi

stage "Windows CLI and unit tests (mingw-w64) under Wine, on loopback"
t0=$SECONDS
if ! command -v x86_64-w64-mingw32-g++ >/dev/null; then
    skip "Windows CLI: mingw-w64 not installed"
elif ! scons -Q -j"$JOBS" core_platform=windows cli tests >"$log_dir/build-windows-cli.log" 2>&1; then
    tail -n 30 "$log_dir/build-windows-cli.log"
    echo "FAILED: build of axis-mocap.exe and unit_tests.exe"
    failed=$((failed + 1))
else
    passed=$((passed + 1))
    echo "passed: build of axis-mocap.exe and unit_tests.exe ($((SECONDS - t0)) s)"
    # Without Wine (or where it cannot start a program) every test reports a skip with the reason.
    run_pytest wine tests/windows
    # The unit tests too (Winsock loopback, threads, files), from the repository root as on Linux.
    if grep -q '^SKIPPED' "$log_dir/wine.log" || ! command -v wine >/dev/null; then
        skip "unit_tests.exe under Wine: Wine cannot run programs here (see above)"
    else
        # Two cases bound wall-clock time or frames per time window; under Wine on a loaded machine
        # those bounds measure the machine, so they run on Linux only (counted as one skip).
        wall_clock="receiver: destruction while connecting*,no heap allocation per frame in steady state"
        skip "under Wine, the wall-clock-bound unit tests: $wall_clock"
        WINEPREFIX=${WINEPREFIX:-$PWD/build/wine-prefix} WINEDEBUG=-all timeout -k 10 1200 \
            wine build/windows-x86_64/tests/unit_tests.exe --no-intro=true --test-case-exclude="$wall_clock" \
            </dev/null >"$log_dir/unit-windows-wine.log" 2>&1
        grep -a -E 'ERROR|FATAL|test cases' "$log_dir/unit-windows-wine.log" | head -n 30
        count_doctest "$log_dir/unit-windows-wine.log"
    fi
    echo "Wine stage: $((SECONDS - t0)) s"
fi

if [ "${SKIP_SANITIZERS:-0}" = 1 ]; then
    skip "sanitizer builds (SKIP_SANITIZERS=1)"
else
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
        run_unit asan-ubsan sanitize=address,undefined
    TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" run_unit tsan sanitize=thread
fi

stage "fuzzing (libFuzzer, ${FUZZ_SECONDS}s per target)"
if [ "${SKIP_FUZZ:-0}" = 1 ]; then
    skip "fuzzing (SKIP_FUZZ=1)"
elif ! command -v clang++ >/dev/null; then
    skip "fuzzing: clang++ not found"
elif ! scons -Q -j"$JOBS" fuzz >"$log_dir/build-fuzz.log" 2>&1; then
    tail -n 30 "$log_dir/build-fuzz.log"
    echo "FAILED: fuzz build"
    failed=$((failed + 1))
else
    for f in build/fuzz/fuzz_*; do
        [ -x "$f" ] || continue
        name=$(basename "$f")
        corpus=build/fuzz-corpus/$name
        mkdir -p "$corpus"
        [ -d "tests/fuzz/seeds/$name" ] && cp -n tests/fuzz/seeds/"$name"/* "$corpus"/ 2>/dev/null
        if "$f" -max_total_time="$FUZZ_SECONDS" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
            -artifact_prefix=build/ "$corpus" >"$log_dir/$name.log" 2>&1; then
            echo "passed: $name ($(grep -a -o 'stat::number_of_executed_units: *[0-9]*' "$log_dir/$name.log" | grep -o '[0-9]*$') runs)"
            passed=$((passed + 1))
        else
            tail -n 40 "$log_dir/$name.log"
            echo "FAILED: $name"
            failed=$((failed + 1))
        fi
    done
fi

stage "Godot GDExtension and headless Godot tests"
if [ "${SKIP_GODOT:-0}" = 1 ]; then
    skip "Godot stage (SKIP_GODOT=1)"
elif [ ! -f godot-cpp/SConstruct ]; then
    skip "Godot stage: godot-cpp/ is not checked out (git submodule update --init godot-cpp)"
elif [ -x tests/godot/run.sh ]; then
    # The extension itself: Linux template_debug (what the headless tests load) and the Windows
    # x86_64 cross-build with mingw-w64, when the Godot API JSON can be had (.ci/fetch_godot_deps.sh).
    build_extension() { # $1 = label, rest = scons arguments
        local label=$1 t0=$SECONDS
        shift
        if scons -Q -j"$JOBS" godot "$@" >"$log_dir/build-godot-$label.log" 2>&1; then
            echo "passed: GDExtension build $label ($((SECONDS - t0)) s)"
            passed=$((passed + 1))
        else
            tail -n 30 "$log_dir/build-godot-$label.log"
            echo "FAILED: GDExtension build $label"
            failed=$((failed + 1))
        fi
    }
    if api_json=$(bash .ci/fetch_godot_deps.sh 2>"$log_dir/fetch-godot-deps.log" | tail -n 1) && [ -f "$api_json" ]; then
        export GODOT_API_JSON=${GODOT_API_JSON:-$api_json}
        # With zig, the library the headless tests load is the release package's own (glibc 2.28,
        # static libc++), and godot-cpp is built once per target and arch for both.
        zig_ready() { python3 -c 'import sys; sys.path.insert(0, "site_scons"); import zig_toolchain as z; sys.exit(not (z.find_zig() and z.find_lipo()))'; }
        if zig_ready; then
            build_extension linux-template_debug-zig toolchain=zig target=template_debug
        else
            build_extension linux-template_debug target=template_debug
        fi
        if command -v x86_64-w64-mingw32-g++ >/dev/null; then
            build_extension windows-x86_64 platform=windows use_mingw=yes arch=x86_64
        else
            skip "Windows GDExtension build: mingw-w64 not installed"
        fi
        # The release zip: zig's Linux x86_64/arm64 and macOS builds and the Windows release build,
        # then its checks (every binary read, the arm64 CLI under qemu, an empty Godot project).
        stage "release package (tools/package.py) and its checks (tests/package)"
        if zig_ready && command -v x86_64-w64-mingw32-g++ >/dev/null; then
            t0=$SECONDS
            if python3 tools/package.py --jobs "$JOBS" >"$log_dir/package.log" 2>&1; then
                passed=$((passed + 1))
                echo "passed: $(tail -n 1 "$log_dir/package.log") ($((SECONDS - t0)) s)"
                run_pytest package tests/package
            else
                tail -n 30 "$log_dir/package.log"
                echo "FAILED: release package (tools/package.py)"
                failed=$((failed + 1))
            fi
        else
            skip "release package: needs zig (pip install $(python3 site_scons/zig_toolchain.py)), llvm-lipo (llvm) and mingw-w64"
        fi
    else
        skip "GDExtension builds: no Godot extension_api.json ($(tail -n 1 "$log_dir/fetch-godot-deps.log"))"
    fi
    stage "headless Godot tests (tests/godot/run.sh)"
    bash tests/godot/run.sh >"$log_dir/godot.log" 2>&1
    rc=$?
    cat "$log_dir/godot.log" | tail -n 60
    line=$(grep -a -E '^(godot: )?[0-9]+ passed, [0-9]+ failed' "$log_dir/godot.log" | tail -n 1)
    if grep -q '^SKIPPED' "$log_dir/godot.log" && [ -z "$line" ]; then
        skipped=$((skipped + 1))
    elif [ -n "$line" ]; then
        passed=$((passed + $(grep -o '[0-9]* passed' <<<"$line" | grep -o '[0-9]*')))
        failed=$((failed + $(grep -o '[0-9]* failed' <<<"$line" | grep -o '[0-9]*')))
        [ $rc -ne 0 ] && [ "$(grep -o '[0-9]* failed' <<<"$line" | grep -o '[0-9]*')" = 0 ] && failed=$((failed + 1))
    else
        echo "FAILED: tests/godot/run.sh printed no result (exit $rc)"
        failed=$((failed + 1))
    fi
    # The Godot receiver as one more consumer of a capture (issue 22): the e2e stage ran before the
    # extension was built here, so it skipped these.
    stage "a capture through the Godot receiver as decode reads it (tests/e2e/test_replay_paths.py -k godot)"
    run_pytest e2e-godot tests/e2e/test_replay_paths.py -k godot
else
    skip "Godot stage: tests/godot/run.sh missing"
fi

stage "benchmarks (informational, ratios against same-process baselines)"
if [ -x bin/axis-mocap ]; then
    bin/axis-mocap bench --quick 2>&1 | tee "$log_dir/bench.jsonl" | head -n 40
    python3 tests/bench/struct_decode.py --quick 2>&1 | tail -n 1
    # The release build (zig, glibc 2.28, libc++) against this development build, alternating.
    [ -x build/zig-linux-x86_64/cli/axis-mocap ] && python3 tests/bench/compare_builds.py --quick --rounds 1 2>&1 | tail -n 1
else
    echo "bin/axis-mocap not built"
fi

echo
echo "total: $passed passed, $failed failed, $skipped skipped"
[ "$failed" = 0 ]
