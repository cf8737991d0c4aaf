#!/usr/bin/env python3
"""Build the release package dist/axis_mocap-<version>.zip (`scons package` runs this).

    tools/package.py [--no-build] [--jobs N]

Laid out for the Godot Asset Library (paths from the project root, no wrapper folder):
    addons/axis_mocap/        the addon: plugin.cfg, .gdextension, editor/, icons/, README.md,
                              LICENSE, and bin/ with exactly the libraries the .gdextension
                              declares (Linux x86_64 and arm64, Windows x86_64, macOS universal;
                              debug and release)
    cli/<platform>/axis-mocap the CLI: linux-x86_64, linux-arm64, macos (universal),
                              windows-x86_64 (axis-mocap.exe)
    cli/.gdignore             so Godot does not scan the CLI folder
The Linux and macOS binaries are the zig builds (scons toolchain=zig; site_scons/zig_toolchain.py
says what they promise: glibc 2.28, macOS 11, static C++ runtime), Windows' the mingw-w64 ones.
It first builds every variant with scons (unless --no-build): that needs godot-cpp and the API
JSON (.ci/fetch_godot_deps.sh), zig (pip install ziglang), llvm-lipo (Debian: llvm) and mingw-w64.
Prints the contents, then the table of every binary (tools/binary_info.py).
"""
import configparser
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import binary_info  # noqa: E402
from version import REPO, version  # noqa: E402

ADDON = "addons/axis_mocap"
GDEXTENSION = os.path.join(REPO, ADDON, "axis_mocap.gdextension")
# The CLI in the zip (cli/<platform>/...) and where its build puts it.
CLIS = {
    "cli/linux-x86_64/axis-mocap": "build/zig-linux-x86_64/cli/axis-mocap",
    "cli/linux-arm64/axis-mocap": "build/zig-linux-arm64/cli/axis-mocap",
    "cli/macos/axis-mocap": "build/zig-macos-universal/cli/axis-mocap",
    "cli/windows-x86_64/axis-mocap.exe": "build/windows-x86_64/cli/axis-mocap.exe",
}
STAGE = os.path.join(REPO, "build", "package")
FIXED_TIME = (2026, 1, 1, 0, 0, 0)  # the same bytes for the same inputs

# The scons runs that produce every file above (the GDExtension ones build debug and release).
BUILDS = [
    ["toolchain=zig", "cli", "godot"],
    ["toolchain=zig", "arch=arm64", "cli", "godot"],
    ["toolchain=zig", "platform=macos", "cli", "godot"],
    ["godot", "platform=windows", "use_mingw=yes", "arch=x86_64"],
    ["core_platform=windows", "cli"],
]


def fail(msg):
    sys.exit("package: " + msg)


def declared_libraries():
    """bin/... paths of the .gdextension's [libraries], which the zip must hold exactly."""
    cfg = configparser.ConfigParser()
    cfg.read(GDEXTENSION, encoding="utf-8")
    return {key: value.strip('"') for key, value in cfg["libraries"].items()}


def addon_files():
    """The addon's source files (tracked by git when this is a checkout), without bin/."""
    try:
        out = subprocess.run(["git", "ls-files", "-z", ADDON], cwd=REPO, capture_output=True, check=True).stdout
        files = [f for f in out.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for root, _, names in os.walk(os.path.join(REPO, ADDON)):
            files += [os.path.relpath(os.path.join(root, n), REPO).replace(os.sep, "/") for n in names]
    return sorted(f for f in files if not f.startswith(ADDON + "/bin/") and not f.endswith(".import")
                  and os.path.isfile(os.path.join(REPO, f)))


def stripped(path, strip_tool):
    """A copy of the mingw CLI without debug info (the build keeps -g; zig's builds link with -s)."""
    os.makedirs(STAGE, exist_ok=True)
    out = os.path.join(STAGE, os.path.basename(path))
    tool = shutil.which(strip_tool)
    if tool:
        subprocess.run([tool, "-o", out, path], check=True)
    else:
        shutil.copy2(path, out)
    return out


def add(zf, arcname, path, executable=False):
    info = zipfile.ZipInfo(arcname, FIXED_TIME)
    info.compress_type = zipfile.ZIP_DEFLATED
    info.external_attr = (0o100755 if executable else 0o100644) << 16
    with open(path, "rb") as f:
        zf.writestr(info, f.read())


def main():
    args = sys.argv[1:]
    jobs = args[args.index("--jobs") + 1] if "--jobs" in args else str(os.cpu_count() or 2)
    if "--no-build" not in args:
        for build in BUILDS:
            cmd = [sys.executable, "-m", "SCons"] if not shutil.which("scons") else ["scons"]
            print("package: scons " + " ".join(build), flush=True)
            if subprocess.run(cmd + ["-Q", "-j" + jobs] + build, cwd=REPO).returncode != 0:
                fail("scons %s failed" % " ".join(build))

    libraries = declared_libraries()
    missing = [p for p in libraries.values() if not os.path.isfile(os.path.join(REPO, ADDON, p))]
    if missing:
        fail("the .gdextension declares libraries that are not built: " + ", ".join(missing))
    for cli in CLIS.values():
        if not os.path.isfile(os.path.join(REPO, cli)):
            fail(cli + " is not built")

    name = "axis_mocap-%s.zip" % version()
    out = os.path.join(REPO, "dist", name)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    entries = [(f, os.path.join(REPO, f), False) for f in addon_files()]
    entries.append((ADDON + "/LICENSE", os.path.join(REPO, "LICENSE"), False))
    entries += [(ADDON + "/" + p, os.path.join(REPO, ADDON, p), False) for p in sorted(set(libraries.values()))]
    gdignore = os.path.join(STAGE, ".gdignore")
    os.makedirs(STAGE, exist_ok=True)
    open(gdignore, "w").close()
    entries.append(("cli/.gdignore", gdignore, False))
    for arcname, built in CLIS.items():
        path = os.path.join(REPO, built)
        if arcname.endswith(".exe"):
            path = stripped(path, "x86_64-w64-mingw32-strip")
        entries.append((arcname, path, True))
    tmp = out + ".tmp"
    with zipfile.ZipFile(tmp, "w") as zf:
        for arcname, path, executable in sorted(entries):
            add(zf, arcname, path, executable)
    os.replace(tmp, out)
    with zipfile.ZipFile(out) as zf:
        for info in zf.infolist():
            print("%10d  %s" % (info.file_size, info.filename))
    print_binaries(out)
    print("package: %s, %d bytes" % (os.path.relpath(out, REPO), os.path.getsize(out)))


def print_binaries(zip_path):
    """The table of every library and program in the zip, read from the zipped bytes."""
    named = []
    with zipfile.ZipFile(zip_path) as zf:
        with tempfile.TemporaryDirectory() as tmp:
            for info in zf.infolist():
                if info.filename in CLIS or info.filename.startswith(ADDON + "/bin/"):
                    named.append((info.filename, binary_info.read(zf.extract(info, tmp))))
            print(binary_info.format_table(binary_info.table_rows(named)))


if __name__ == "__main__":
    main()
