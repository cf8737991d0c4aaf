"""The release zip (dist/axis_mocap-<version>.zip, from `scons package`) as a user gets it.

- its layout: the addon with exactly the libraries its .gdextension declares, LICENSE, README,
  icons; the CLI for Linux x86_64 and arm64, macOS and Windows next to it; plugin.cfg at the
  release version;
- every library and program, read by tools/binary_info.py (no tool needed): format and
  architecture (ELF x86_64/aarch64, PE x86_64, Mach-O with an arm64 and an x86_64 slice), the
  .gdextension's entry symbol exported (on Linux nothing else; on macOS only libc++abi's weak
  operator new/delete besides), the highest GLIBC version needed (at most
  site_scons/zig_toolchain.py's baseline, no GLIBCXX at all), the C++
  runtime linked statically, the DLLs imported (only Windows' own) or dylibs linked (only
  libSystem), the minimum macOS, a code signature on the arm64 slice. The table is printed;
- unpacked into an empty Godot project: after Godot's import pass the classes load, and a
  receiver on the simulator drives a rig through AxisMocapModifier3D (headless).
Skipped with the reason when the zip is not built or Godot 4.4+ is missing. The arm64 CLI runs
under qemu-user in test_arm64_qemu.py.
"""
import configparser
import os
import re
import shutil
import stat
import subprocess
import sys
import zipfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, os.path.join(ROOT, "site_scons"))
import binary_info  # noqa: E402
import zig_toolchain  # noqa: E402
from version import version  # noqa: E402

VERSION = version()
ZIP = os.path.join(ROOT, "dist", "axis_mocap-%s.zip" % VERSION)
ADDON = "addons/axis_mocap/"
CLIS = {"cli/linux-x86_64/axis-mocap": ("linux", "x86_64"), "cli/linux-arm64/axis-mocap": ("linux", "arm64"),
        "cli/macos/axis-mocap": ("macos", None), "cli/windows-x86_64/axis-mocap.exe": ("windows", "x86_64")}
# What a user's system has: glibc's own libraries; Windows' DLLs (never MinGW's runtime DLLs).
GLIBC_LIBS = ("libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "librt.so.1", "ld-linux-x86-64.so.2",
              "ld-linux-aarch64.so.1")
WINDOWS_DLLS = ("kernel32.dll", "ws2_32.dll", "msvcrt.dll", "advapi32.dll", "user32.dll", "shell32.dll",
                "ole32.dll", "bcrypt.dll", "ntdll.dll", "iphlpapi.dll")
MACOS_DYLIBS = ("/usr/lib/libSystem.B.dylib",)


@pytest.fixture(scope="module")
def package():
    if not os.path.isfile(ZIP):
        pytest.skip("%s is not built (scons package)" % os.path.relpath(ZIP, ROOT))
    with zipfile.ZipFile(ZIP) as zf:
        assert zf.testzip() is None
        yield zf


@pytest.fixture(scope="module")
def unpacked(package, tmp_path_factory):
    out = tmp_path_factory.mktemp("package")
    for info in package.infolist():
        path = package.extract(info, out)
        mode = info.external_attr >> 16
        if mode:
            os.chmod(path, stat.S_IMODE(mode))
    return out


def gdextension(zf):
    cfg = configparser.ConfigParser()
    cfg.read_string(zf.read(ADDON + "axis_mocap.gdextension").decode())
    return cfg


def test_layout(package):
    names = set(package.namelist())
    cfg = gdextension(package)
    declared = {ADDON + v.strip('"') for v in cfg["libraries"].values()}
    in_bin = {n for n in names if n.startswith(ADDON + "bin/")}
    assert in_bin == declared, "bin/ must hold exactly what the .gdextension declares"
    keys = set(cfg["libraries"])
    for want in ("linux.debug.x86_64", "linux.release.x86_64", "linux.debug.arm64", "linux.release.arm64",
                 "windows.debug.x86_64", "windows.release.x86_64", "macos.debug", "macos.release"):
        assert want in keys, want
    for f in ("plugin.cfg", "axis_mocap.gdextension", "LICENSE", "README.md", "editor/axis_mocap_plugin.gd"):
        assert ADDON + f in names, f
    for icon in cfg["icons"].values():
        assert ADDON + icon.strip('"') in names, icon
    assert set(CLIS) | {"cli/.gdignore"} <= names
    assert all(n.startswith((ADDON, "cli/")) for n in names), sorted(names)
    assert not any(n.endswith((".import", ".os", ".o")) or "/.godot/" in n for n in names)
    plugin = package.read(ADDON + "plugin.cfg").decode()
    assert 'version="%s"' % VERSION in plugin


def check_binary(path, platform, arch, kind, entry=None):
    """Every promise of the release build about one binary; returns its Binary for the table."""
    b = binary_info.read(path)
    name = os.path.basename(path)
    assert b.kind == kind, "%s is a %s, not a %s" % (name, b.kind, kind)
    want_format = {"linux": "ELF", "windows": "PE", "macos": "Mach-O"}[platform]
    assert b.format == want_format, "%s is %s, not %s" % (name, b.format, want_format)
    arches = sorted(s.arch for s in b.slices)
    want_arches = sorted(zig_toolchain.MACOS_SLICES) if platform == "macos" else [arch]
    assert arches == want_arches, "%s holds %s, not %s" % (name, arches, want_arches)
    for s in b.slices:
        where = "%s (%s)" % (name, s.arch)
        if entry:
            assert entry in s.exports, "%s: %s not exported" % (where, entry)
            if platform == "linux":
                # Symbols hidden (a version script): the static libc++'s operator new & co. stay inside.
                assert s.exports == {entry}, "%s exports more than %s: %s" % (where, entry, sorted(s.exports)[:20])
            elif platform == "macos":
                # zig 0.17's Mach-O linker ignores -exported_symbols_list: libc++abi's operator
                # new/delete stay exported as weak definitions, which dyld coalesces across images
                # (one allocator pair in the process). Nothing else may leave the library.
                extra = {n for n in s.exports - {entry} if not n.startswith(("_Znw", "_Zna", "_Zdl", "_Zda"))}
                assert extra <= {"_mh_dylib_header", "__dso_handle"}, "%s exports %s" % (where, sorted(extra)[:20])
        assert s.cxx_runtime == "static", "%s: C++ runtime %s" % (where, s.cxx_runtime)
        if platform == "linux":
            baseline = binary_info._version(zig_toolchain.GLIBC_BASELINE)
            assert s.glibc and s.glibc <= baseline, "%s needs GLIBC_%s (baseline %s)" % (
                where, ".".join(map(str, s.glibc or ())), zig_toolchain.GLIBC_BASELINE)
            assert s.glibcxx is None, "%s needs GLIBCXX_%s" % (where, ".".join(map(str, s.glibcxx)))
            assert set(s.needed) <= set(GLIBC_LIBS), "%s loads %s" % (where, s.needed)
        elif platform == "windows":
            dlls = [d.lower() for d in s.needed]
            assert "kernel32.dll" in dlls, "%s: no kernel32.dll import (misread?)" % where
            others = [d for d in dlls if d not in WINDOWS_DLLS and not d.startswith(("api-ms-win-", "ext-ms-win-"))]
            assert not others, "%s imports DLLs a user's Windows lacks: %s" % (where, others)
        else:
            assert s.needed and set(s.needed) <= set(MACOS_DYLIBS), "%s links %s" % (where, s.needed)
            assert s.min_os == "macOS %s" % zig_toolchain.MACOS_MIN, "%s: minimum %s" % (where, s.min_os)
            if s.arch == "arm64":  # Intel Macs run unsigned code; zig signs the arm64 slice ad hoc
                assert s.signed, "%s has no code signature (Apple Silicon refuses to run it)" % where
    return b


def test_every_binary(package, unpacked):
    """Each library the .gdextension declares and each CLI, then the table of them all."""
    cfg = gdextension(package)
    entry = cfg["configuration"]["entry_symbol"].strip('"')
    named = []
    for key, rel in sorted(cfg["libraries"].items()):
        parts = key.split(".")
        platform, build, arch = parts[0], parts[1], parts[2] if len(parts) > 2 else None
        arcname = ADDON + rel.strip('"')
        assert ("template_" + build) in os.path.basename(arcname), key
        named.append((arcname, check_binary(os.path.join(unpacked, arcname), platform, arch, "library", entry)))
    for arcname, (platform, arch) in CLIS.items():
        named.append((arcname, check_binary(os.path.join(unpacked, arcname), platform, arch, "program")))
    print("\n" + binary_info.format_table(binary_info.table_rows(named)))


def test_linux_cli_runs(unpacked):
    linux = os.path.join(unpacked, "cli", "linux-x86_64", "axis-mocap")
    res = subprocess.run([linux, "help"], capture_output=True, timeout=60)
    assert res.returncode == 0 and b"usage: axis-mocap" in res.stdout


def test_binary_reader_catches_regressions():
    """The checks above fail on what the native build makes (GLIBC_2.34, libstdc++.so.6), so they
    can fail: read the development CLI when it is built."""
    native = os.path.join(ROOT, "bin", "axis-mocap")
    if not os.path.isfile(native):
        pytest.skip("bin/axis-mocap is not built (scons tests)")
    b = binary_info.read(native)
    if b.slices[0].cxx_runtime == "static":
        pytest.skip("bin/axis-mocap is itself a static-runtime build")
    with pytest.raises(AssertionError, match="C\\+\\+ runtime dynamic"):
        check_binary(native, "linux", b.slices[0].arch, "program")


CHECK_GD = """extends SceneTree
# Runs in an empty project that holds only the unpacked release zip.

var receiver: Node
var skeleton: Skeleton3D
var moved := 0.0


func _initialize() -> void:
	_run.call_deferred()


func _run() -> void:
	for c in ["AxisMocapReceiver", "MocapSkeleton", "AxisMocapModifier3D", "AxisMocapRecorder"]:
		if not ClassDB.class_exists(c):
			print("CHECK missing class " + c)
			quit(1)
			return
	print("CHECK classes loaded")
	receiver = ClassDB.instantiate("AxisMocapReceiver")
	receiver.set("simulate", true)
	root.add_child(receiver)
	skeleton = preload("res://rigs.gd").axis_rig()  # tests/godot/project/rigs.gd, copied here
	root.add_child(skeleton)
	var mocap: Resource = ClassDB.instantiate("MocapSkeleton")
	var mapped: Dictionary = mocap.auto_map(skeleton)
	print("CHECK mapped %d bones" % mapped["mapped"])
	var modifier: Node = ClassDB.instantiate("AxisMocapModifier3D")
	modifier.set("mocap_skeleton", mocap)
	skeleton.add_child(modifier)
	modifier.set("receiver", modifier.get_path_to(receiver))
	skeleton.skeleton_updated.connect(_measure)
	var start := Time.get_ticks_msec()
	while Time.get_ticks_msec() - start < 20000:  # a bound: the simulator's frames come at 60 Hz
		await process_frame
		if moved > 5.0:
			print("CHECK rig driven: LeftUpLeg %.1f deg from its rest" % moved)
			quit(0)
			return
	print("CHECK rig not driven (largest swing %.2f deg)" % moved)
	quit(1)


func _measure() -> void:
	var bone := skeleton.find_bone("LeftUpLeg")
	var q := skeleton.get_bone_pose_rotation(bone)
	moved = maxf(moved, rad_to_deg(q.angle_to(skeleton.get_bone_rest(bone).basis.get_rotation_quaternion())))
"""


def godot_binary():
    godot = shutil.which(os.environ.get("GODOT", "godot"))
    if not godot:
        pytest.skip("no Godot binary (set GODOT=/path/to/godot 4.4+)")
    out = subprocess.run([godot, "--headless", "--version"], capture_output=True, timeout=120).stdout.decode()
    ver = out.strip().splitlines()[-1] if out.strip() else ""
    m = re.match(r"(\d+)\.(\d+)", ver)
    if not m or (int(m.group(1)), int(m.group(2))) < (4, 4):
        pytest.skip("%s is not Godot 4.4+ (%s)" % (godot, ver or "unknown"))
    return godot


def test_in_an_empty_godot_project(package, tmp_path):
    godot = godot_binary()
    project = tmp_path / "empty_project"
    project.mkdir()
    (project / "project.godot").write_text('config_version=5\n\n[application]\n\nconfig/name="empty"\n'
                                           'config/features=PackedStringArray("4.4")\n')
    package.extractall(project)
    (project / "check.gd").write_text(CHECK_GD)
    shutil.copy(os.path.join(ROOT, "tests", "godot", "project", "rigs.gd"), project / "rigs.gd")
    # What opening the project in the editor does first: scan, import, list the extension.
    imp = subprocess.run([godot, "--headless", "--path", str(project), "--import"], capture_output=True,
                         timeout=300)
    ext_list = project / ".godot" / "extension_list.cfg"
    assert ext_list.is_file(), "the import pass wrote no extension_list.cfg:\n" + imp.stdout.decode()[-2000:]
    assert "res://addons/axis_mocap/axis_mocap.gdextension" in ext_list.read_text()
    run = subprocess.run([godot, "--headless", "--path", str(project), "-s", "res://check.gd"], capture_output=True,
                         timeout=300)
    log = run.stdout.decode(errors="replace") + run.stderr.decode(errors="replace")
    assert run.returncode == 0 and "CHECK rig driven" in log, log[-3000:]
    assert "SCRIPT ERROR" not in log, log[-3000:]
