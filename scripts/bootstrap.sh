#!/usr/bin/env bash
# From a fresh Linux clone to something that moves, in one command (README, first section):
#   1. installs the Debian/Ubuntu packages of .ci/apt_packages (with sudo when not root);
#   2. fetches godot-cpp and Godot's extension_api.json (.ci/fetch_godot_deps.sh);
#   3. builds the core, the CLI, the unit tests and the GDExtension (debug and release), which
#      also copies the addon into demo_project/ (tools/install_addon.py);
#   4. opens the demo when Godot 4.4+ is on PATH (or $GODOT); otherwise says where to get Godot
#      and runs the CLI's Axis Studio simulator with `dump` reading it for a few seconds.
# Then `bash .ci/run` runs the tests.
set -eu
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}
say() { printf '\n== %s\n' "$*"; }

say "1/4 packages"
if command -v apt-get >/dev/null; then
    sudo=""
    [ "$(id -u)" = 0 ] || sudo=sudo
    need=""
    for pkg in $(grep -v '^#' .ci/apt_packages); do
        dpkg -s "$pkg" >/dev/null 2>&1 || need="$need $pkg"
    done
    command -v cargo >/dev/null || need="$need cargo" # fetches the API JSON from crates.io
    if [ -n "$need" ]; then
        echo "installing:$need"
        $sudo apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq $need >/dev/null
    fi
else
    echo "no apt-get: install by hand what .ci/apt_packages lists (SCons, a C++17 compiler, GLM, doctest)"
fi
python3 -c 'import pytest' 2>/dev/null || python3 -m pip install -q pytest || true
# zig, for the release builds (scons package); the development build below does not need it.
python3 -c 'import ziglang' 2>/dev/null || python3 -m pip install -q "$(python3 site_scons/zig_toolchain.py)" || true

say "2/4 godot-cpp and Godot's extension_api.json"
GODOT_API_JSON=$(bash .ci/fetch_godot_deps.sh | tail -n 1)
export GODOT_API_JSON
echo "API: $GODOT_API_JSON"

say "3/4 build (core, CLI, unit tests, GDExtension; about 5 minutes the first time)"
scons -Q -j"$JOBS" tests godot
echo "built bin/axis-mocap and addons/axis_mocap/bin/; the addon is copied into demo_project/addons/"

say "4/4 run"
godot=$(command -v "${GODOT:-godot}" || true)
version=""
[ -n "$godot" ] && version=$("$godot" --headless --version 2>/dev/null | tail -n 1 || true)
case "$version" in
    4.[4-9]* | 4.[1-9][0-9]* | [5-9].*)
        if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
            echo "Godot $version: opening the demo (the simulator drives it while nothing answers on port 7001)."
            echo "To edit it instead: $godot --editor --path demo_project"
            exec "$godot" --path demo_project
        fi
        echo "Godot $version found but no display; on a desktop run: $godot --path demo_project"
        ;;
    *)
        echo "No Godot 4.4+ on PATH${version:+ (found $version)}. Get it from https://godotengine.org/download"
        echo "(Linux: unzip, then put the binary on PATH as 'godot'), then run: godot --path demo_project"
        ;;
esac
echo
echo "Meanwhile, the CLI: an Axis Studio simulator on loopback, and 'dump' reading it for 4 seconds."
out=$(mktemp)
bin/axis-mocap serve --tcp 0 --avatars 2 --names Alice,Bob --duration 6 >"$out" &
server=$!
for _ in $(seq 50); do
    grep -q '^serving tcp' "$out" && break
    sleep 0.1
done
line=$(head -n 1 "$out")
echo "$line"
bin/axis-mocap dump "127.0.0.1:${line##*:}" --duration 4 || true
kill "$server" 2>/dev/null || true
wait "$server" 2>/dev/null || true
rm -f "$out"
echo
echo "Next: bash .ci/run   (the tests; the last line is 'total: N passed, N failed, N skipped')"
