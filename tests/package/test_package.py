"""The release zip (dist/axis_mocap-<version>.zip, from `scons package`) as a user gets it.

- its layout: the addon with exactly the libraries its .gdextension declares, LICENSE, README,
  icons; the CLI for Linux and Windows next to it; plugin.cfg at the release version;
- every library and program: the architecture in its ELF/PE header, and for the libraries the
  .gdextension's entry symbol among the exports (readelf / objdump);
- unpacked into an empty Godot project: after Godot's import pass the classes load, and a
  receiver on the simulator drives a rig through AxisMocapModifier3D (headless).
Skipped with the reason when the zip is not built, a binutils tool or Godot 4.4+ is missing.
"""
import configparser
import os
import re
import shutil
import stat
import struct
import subprocess
import sys
import zipfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from version import version  # noqa: E402

VERSION = version()
ZIP = os.path.join(ROOT, "dist", "axis_mocap-%s.zip" % VERSION)
ADDON = "addons/axis_mocap/"
ELF_MACHINES = {"x86_64": 62, "arm64": 183}  # EM_X86_64, EM_AARCH64
PE_MACHINES = {"x86_64": 0x8664}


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
                 "windows.debug.x86_64", "windows.release.x86_64"):
        assert want in keys, want
    for f in ("plugin.cfg", "axis_mocap.gdextension", "LICENSE", "README.md", "editor/axis_mocap_plugin.gd"):
        assert ADDON + f in names, f
    for icon in cfg["icons"].values():
        assert ADDON + icon.strip('"') in names, icon
    assert {"cli/axis-mocap", "cli/axis-mocap.exe", "cli/.gdignore"} <= names
    assert all(n.startswith((ADDON, "cli/")) for n in names), sorted(names)
    assert not any(n.endswith((".import", ".os", ".o")) or "/.godot/" in n for n in names)
    plugin = package.read(ADDON + "plugin.cfg").decode()
    assert 'version="%s"' % VERSION in plugin


def elf_machine(path):
    with open(path, "rb") as f:
        head = f.read(20)
    assert head[:4] == b"\x7fELF", path
    return struct.unpack_from("<H", head, 18)[0]


def pe_machine(path):
    with open(path, "rb") as f:
        data = f.read(4096)
    assert data[:2] == b"MZ", path
    pe = struct.unpack_from("<I", data, 0x3C)[0]
    assert data[pe:pe + 4] == b"PE\0\0", path
    return struct.unpack_from("<H", data, pe + 4)[0]


def elf_exports(path):
    tool = shutil.which("readelf")
    if not tool:
        pytest.skip("readelf not found (binutils)")
    out = subprocess.run([tool, "--dyn-syms", "-W", path], capture_output=True, check=True).stdout.decode()
    # Num: Value Size Type Bind Vis Ndx Name; defined symbols have a section number, not UND.
    return {f[7] for f in (line.split() for line in out.splitlines()) if len(f) >= 8 and f[6] != "UND"}


def pe_exports(path):
    tool = shutil.which("x86_64-w64-mingw32-objdump") or shutil.which("objdump")
    if not tool:
        pytest.skip("objdump not found (binutils-mingw-w64)")
    out = subprocess.run([tool, "-p", path], capture_output=True, check=True).stdout.decode()
    table = out.split("[Ordinal/Name Pointer] Table", 1)
    return set(re.findall(r"\[\s*\d+\]\s+(\S+)", table[1].split("\n\n", 1)[0])) if len(table) > 1 else set()


def test_every_library_has_its_architecture_and_entry_symbol(package, unpacked):
    cfg = gdextension(package)
    entry = cfg["configuration"]["entry_symbol"].strip('"')
    for key, rel in cfg["libraries"].items():
        platform, build, arch = key.split(".")
        path = os.path.join(unpacked, ADDON, rel.strip('"'))
        assert ("template_" + build) in os.path.basename(path), key
        if platform == "linux":
            assert elf_machine(path) == ELF_MACHINES[arch], key
            exports = elf_exports(path)
        else:
            assert platform == "windows" and path.endswith(".dll"), key
            assert pe_machine(path) == PE_MACHINES[arch], key
            exports = pe_exports(path)
        assert entry in exports, "%s: %s not exported" % (key, entry)


def test_cli_programs(unpacked):
    linux = os.path.join(unpacked, "cli", "axis-mocap")
    assert elf_machine(linux) == ELF_MACHINES["x86_64"]
    res = subprocess.run([linux, "help"], capture_output=True, timeout=60)
    assert res.returncode == 0 and b"usage: axis-mocap" in res.stdout
    exe = os.path.join(unpacked, "cli", "axis-mocap.exe")
    assert pe_machine(exe) == PE_MACHINES["x86_64"]
    # The .exe runs under Wine in tests/windows; here only its imports: no DLL but Windows' own.
    tool = shutil.which("x86_64-w64-mingw32-objdump") or shutil.which("objdump")
    if tool:
        dump = subprocess.run([tool, "-p", exe], capture_output=True, check=True).stdout.decode()
        dlls = {d.lower() for d in re.findall(r"DLL Name: (\S+)", dump)}
        assert "ws2_32.dll" in dlls
        assert not {d for d in dlls if d.startswith(("libstdc++", "libgcc", "libwinpthread"))}, dlls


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
