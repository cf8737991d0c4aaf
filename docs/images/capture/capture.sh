#!/bin/sh
# Takes the screenshots of docs/user_guide.md in a real Godot under Xvfb: the editor ones
# (docs/images/editor_*.png) in a copy of demo_project/ with screenshot_probe.gd as a second
# plugin, then the running demo (docs/images/demo_walk.png).
#   docs/images/capture/capture.sh            (GODOT=/path/to/godot to pick the binary)
# Needs xvfb-run, a Godot 4.4 editor build with OpenGL, and the extension built
# (scons godot target=template_debug).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
godot=${GODOT:-godot}
work=$(mktemp -d)
log=$(mktemp)
trap 'rm -rf "$work" "$log"' EXIT

(cd "$root/demo_project" && tar --exclude=.godot --exclude=addons -cf - .) | (cd "$work" && tar -xf -)
mkdir -p "$work/addons/screenshot_probe" "$work/.godot"
ln -s "$root/addons/axis_mocap" "$work/addons/axis_mocap"
cp "$here/screenshot_probe.gd" "$work/addons/screenshot_probe/probe.gd"
printf '[plugin]\nname="screenshot probe"\ndescription="docs screenshots"\nauthor="axis_mocap"\nversion="1"\nscript="probe.gd"\n' \
    >"$work/addons/screenshot_probe/plugin.cfg"
echo "res://addons/axis_mocap/axis_mocap.gdextension" >"$work/.godot/extension_list.cfg"

# The first start imports the project; the second, with the probe enabled, opens it imported.
timeout 300 "$godot" --headless --editor --path "$work" --quit-after 300 >/dev/null 2>&1 || true
sed -i 's|enabled=PackedStringArray("res://addons/axis_mocap/plugin.cfg")|enabled=PackedStringArray("res://addons/axis_mocap/plugin.cfg", "res://addons/screenshot_probe/plugin.cfg")|' \
    "$work/project.godot"
AXIS_SCREENSHOT_DIR="$root/docs/images" timeout 300 xvfb-run -a -s "-screen 0 1600x1000x24" "$godot" \
    --rendering-driver opengl3 --editor --resolution 1600x1000 --path "$work" res://main.tscn \
    >"$log" 2>&1 || true
grep -E "^SCREENSHOT|SCRIPT ERROR" "$log" || tail -n 20 "$log"

# The running demo (docs/images/demo_walk.png): frame 100 of a movie written at 30 fps, by
# then the simulator fallback has been running for about two seconds of game time.
mkdir -p "$work/movie"
timeout 300 xvfb-run -a -s "-screen 0 1600x1000x24" "$godot" --rendering-driver opengl3 --path "$work" \
    --resolution 1200x675 --write-movie "$work/movie/frame.png" --fixed-fps 30 --quit-after 101 >"$log" 2>&1 || true
if [ -f "$work/movie/frame00000100.png" ]; then
    cp "$work/movie/frame00000100.png" "$root/docs/images/demo_walk.png"
    echo "SCREENSHOT $root/docs/images/demo_walk.png"
else
    tail -n 20 "$log"
fi
