"""The zig cross toolchain (PyPI `ziglang`) for the release binaries: `scons toolchain=zig ...`.

One home for what the release binaries promise, which the SConstruct, the GDExtension build
(src/godot/SCsub), godot-cpp's macOS tool (site_scons/godot_cpp_tools/macos.py), tools/package.py
and tests/package read from here:
  - Linux x86_64 and arm64 against glibc 2.28 (the baseline of Godot's own Linux builds: Ubuntu
    20.04, Debian 10/11, RHEL 8 and newer), C++ runtime (zig's libc++) linked statically;
  - macOS 11 or newer, one arm64 and one x86_64 slice combined with llvm-lipo, libc++ linked
    statically as well (the system's libc++ on macOS 11 marks parts of C++17 unavailable, and a
    private copy with hidden symbols cannot clash with the one Godot uses), no Apple SDK.
zig is found as zig=PATH, $ZIG, `zig` on PATH, else the `ziglang` module of this or the PATH's
python3 (`python3 -m pip install ziglang==<ZIG_VERSION>`; `python3 site_scons/zig_toolchain.py`
prints that pin, which .ci/run and scripts/bootstrap.sh install).
"""
import os
import shutil
import subprocess
import sys

ZIG_VERSION = "0.17.1"
GLIBC_BASELINE = "2.28"
MACOS_MIN = "11.0"
PLATFORMS = ("linux", "macos")
ARCHES = ("x86_64", "arm64")
# The slices of a macOS universal binary, in lipo's order.
MACOS_SLICES = ("x86_64", "arm64")

_ZIG_ARCH = {"x86_64": "x86_64", "arm64": "aarch64"}
# Flags godot-cpp's platform tools add for gcc/Apple clang that zig spells otherwise or does not
# need: the CPU comes from -mcpu=baseline, the architecture from the target triple, clang has
# no -fno-gnu-unique (GCC's, for hot reload; clang emits no STB_GNU_UNIQUE symbols), and no
# framework is linked (nothing uses Cocoa, and there is no SDK to link it from).
_DROP_FLAGS = ("-m64", "-march=x86-64", "-march=armv8-a", "-Wl,-undefined,dynamic_lookup", "-fno-gnu-unique")
_DROP_PAIRS = ("-arch", "-framework")

_found = None


def pip_spec():
    return "ziglang==" + ZIG_VERSION


def triple(platform, arch):
    """zig's target for `platform` (linux, macos) and `arch` (x86_64, arm64)."""
    if platform == "linux":
        return "%s-linux-gnu.%s" % (_ZIG_ARCH[arch], GLIBC_BASELINE)
    return "%s-macos.%s" % (_ZIG_ARCH[arch], MACOS_MIN)


def _ziglang_dir(python):
    try:
        out = subprocess.run([python, "-c", "import os, ziglang; print(os.path.dirname(ziglang.__file__))"],
                             capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.SubprocessError):
        return None
    path = os.path.join(out.stdout.strip(), "zig")
    return path if out.returncode == 0 and os.path.isfile(path) else None


def find_zig(explicit=None):
    """The zig executable, or None. SCons' own python may not be the one pip installed into."""
    global _found
    if _found is None:
        candidates = [explicit, os.environ.get("ZIG"), shutil.which("zig")]
        found = next((c for c in candidates if c and os.path.isfile(c)), None)
        for python in (sys.executable, shutil.which("python3")):
            if found is None and python:
                found = _ziglang_dir(python)
        _found = found or ""
    return _found or None


def zig_version(zig):
    return subprocess.run([zig, "version"], capture_output=True, text=True, timeout=60).stdout.strip()


def find_lipo():
    """llvm-lipo (Debian's `llvm`: /usr/bin/llvm-lipo-<N>, /usr/lib/llvm-<N>/bin/llvm-lipo)."""
    found = shutil.which("llvm-lipo")
    if found:
        return found
    for n in range(30, 10, -1):
        for path in (shutil.which("llvm-lipo-%d" % n), "/usr/lib/llvm-%d/bin/llvm-lipo" % n):
            if path and os.path.isfile(path):
                return path
    return None


def slices(arguments):
    """(platform, [arch, ...]) of a `toolchain=zig` command line: arch= gives one slice, else
    Linux builds x86_64 and macOS both (the universal binary)."""
    platform = arguments.get("platform", "linux")
    if "arch" in arguments:
        return platform, [{"aarch64": "arm64"}.get(arguments["arch"], arguments["arch"])]
    return platform, list(MACOS_SLICES) if platform == "macos" else ["x86_64"]


def universal(env, target, parts):
    """A Command joining the slices `parts` into the universal Mach-O `target` (llvm-lipo)."""
    lipo = find_lipo()
    if not lipo:
        print("axis_mocap: a macOS universal build needs llvm-lipo (Debian: apt-get install llvm)")
        env.Exit(1)
    out = env.Command(target, parts, '"%s" -create $SOURCES -output $TARGET' % lipo)
    env.NoCache(out)
    return out


def require(env, explicit=None):
    """zig's path, or exit with how to get it."""
    zig = find_zig(explicit)
    if not zig:
        print("axis_mocap: toolchain=zig needs zig: python3 -m pip install %s (or zig=PATH)" % pip_spec())
        env.Exit(1)
    have = zig_version(zig)
    if have != ZIG_VERSION:
        print("axis_mocap: warning: zig %s at %s; the release build is pinned to %s (pip install %s)"
              % (have, zig, ZIG_VERSION, pip_spec()))
    return zig


def apply(env, platform, arch, zig):
    """Make `env` compile and link with zig for `platform`/`arch` (idempotent)."""
    if platform not in PLATFORMS or arch not in ARCHES:
        print("axis_mocap: toolchain=zig builds platform=%s with arch=%s (got %s, %s)"
              % ("|".join(PLATFORMS), "|".join(ARCHES), platform, arch))
        env.Exit(1)
    target = "-target %s -mcpu=baseline" % triple(platform, arch)
    env["CC"] = env["SHCC"] = "%s cc %s" % (zig, target)
    env["CXX"] = env["SHCXX"] = "%s c++ %s" % (zig, target)
    env["LINK"] = env["SHLINK"] = env["CXX"]
    env["AR"] = "%s ar" % zig
    # zig keeps its built libc++ and glibc stubs in its cache (~/.cache/zig); godot-cpp's env
    # passes only PATH to the commands.
    for var in ("HOME", "XDG_CACHE_HOME", "ZIG_GLOBAL_CACHE_DIR", "ZIG_LOCAL_CACHE_DIR"):
        if var in os.environ:
            env["ENV"][var] = os.environ[var]
    env["RANLIB"] = "%s ranlib" % zig
    for key in ("CCFLAGS", "CXXFLAGS", "CFLAGS", "LINKFLAGS"):
        flags = list(env.get(key, []))
        kept = []
        i = 0
        while i < len(flags):
            flag = str(flags[i])
            if flag in _DROP_PAIRS:
                i += 2
                continue
            if flag not in _DROP_FLAGS:
                kept.append(flags[i])
            i += 1
        env[key] = kept
    # zig tells a link input's kind by its extension, and knows no SCons-style ".os".
    env["SHOBJSUFFIX"] = ".o"
    if platform == "macos":
        env["SHLIBSUFFIX"] = ".dylib"
        # libSystem holds pthread; zig ships no separate stub for it.
        env["LIBS"] = [lib for lib in env.get("LIBS", []) if str(lib) != "pthread"]
    if platform == "linux":
        # zig's shared objects do not call __cxa_finalize when unloaded (no crtbegin): the
        # destructors of the statically linked libc++ and of our statics, registered with
        # __cxa_atexit, would then run at exit after Godot unloaded the extension (SIGSEGV at
        # every exit). The library stays mapped until the process ends (reloadable = false).
        env.Append(LINKFLAGS=["-Wl,-z,nodelete"])
    # One binary per target, stripped at link time (no strip tool for every format afterwards,
    # and stripping a signed Mach-O would break its signature).
    if "-s" not in [str(f) for f in env["LINKFLAGS"]]:
        env.Append(LINKFLAGS=["-s"])


if __name__ == "__main__":
    print(pip_spec())
