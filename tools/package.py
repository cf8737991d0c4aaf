#!/usr/bin/env python3
"""Build the release package dist/axis_mocap-<version>.zip (`scons package` runs this).

    tools/package.py [--no-build] [--jobs N]

Laid out for the Godot Asset Library (paths from the project root, no wrapper folder):
    addons/axis_mocap/        the addon: plugin.cfg, .gdextension, editor/, icons/, README.md,
                              LICENSE, and bin/ with exactly the libraries the .gdextension
                              declares (Linux x86_64 and arm64, Windows x86_64; debug and release)
    cli/axis-mocap            the CLI for Linux x86_64, and cli/axis-mocap.exe for Windows x86_64
    cli/.gdignore             so Godot does not scan the CLI folder
It first builds every variant with scons (unless --no-build): that needs godot-cpp and the API
JSON (.ci/fetch_godot_deps.sh), mingw-w64 and g++-aarch64-linux-gnu. Prints the contents.
"""
import configparser
import os
import shutil
import subprocess
import sys
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from version import REPO, version  # noqa: E402

ADDON = "addons/axis_mocap"
GDEXTENSION = os.path.join(REPO, ADDON, "axis_mocap.gdextension")
LINUX_CLI = os.path.join(REPO, "bin", "axis-mocap")
WINDOWS_CLI = os.path.join(REPO, "build", "windows-x86_64", "cli", "axis-mocap.exe")
STAGE = os.path.join(REPO, "build", "package")
FIXED_TIME = (2026, 1, 1, 0, 0, 0)  # the same bytes for the same inputs

# The scons runs that produce every file above (the GDExtension ones build debug and release).
BUILDS = [
    ["godot"],
    ["godot", "arch=arm64"],
    ["godot", "platform=windows", "use_mingw=yes", "arch=x86_64"],
    ["cli"],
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
    """A copy of the CLI without debug info (the build keeps -g for debugging)."""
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
    for cli in (LINUX_CLI, WINDOWS_CLI):
        if not os.path.isfile(cli):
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
    entries.append(("cli/axis-mocap", stripped(LINUX_CLI, "strip"), True))
    entries.append(("cli/axis-mocap.exe", stripped(WINDOWS_CLI, "x86_64-w64-mingw32-strip"), True))
    tmp = out + ".tmp"
    with zipfile.ZipFile(tmp, "w") as zf:
        for arcname, path, executable in sorted(entries):
            add(zf, arcname, path, executable)
    os.replace(tmp, out)
    with zipfile.ZipFile(out) as zf:
        for info in zf.infolist():
            print("%10d  %s" % (info.file_size, info.filename))
    print("package: %s, %d bytes" % (os.path.relpath(out, REPO), os.path.getsize(out)))


if __name__ == "__main__":
    main()
