#!/bin/sh
# Takes the editor screenshots of docs/user_guide.md (docs/images/editor_*.png) in a real Godot
# editor under Xvfb: a copy of demo_project/ with screenshot_probe.gd as a second plugin.
#   docs/images/capture/capture.sh            (GODOT=/path/to/godot to pick the binary)
# Needs xvfb-run, a Godot 4.4 editor build with OpenGL, and the extension built
# (scons godot target=template_debug).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
godot=${GODOT:-godot}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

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
    --rendering-driver opengl3 --editor --resolution 1600x1000 --path "$work" res://main.tscn 2>&1 |
    grep -E "^SCREENSHOT|ERROR|SCRIPT" || true
