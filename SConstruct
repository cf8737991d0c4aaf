#!/usr/bin/env python
# axis_mocap build.
#
#   scons tests          engine-free core, CLI and unit tests (no godot-cpp needed)
#   scons test           build and run the unit tests
#   scons                the above, plus the GDExtension when godot-cpp/ is checked out
#   scons sanitize=address,undefined tests   ASan/UBSan build (in build/asan-ubsan/)
#   scons sanitize=thread tests              TSan build (in build/tsan/)
#   scons fuzz           libFuzzer targets (clang)
#   scons core_platform=windows cli tests    Windows x86_64 cross-build with mingw-w64 (in
#                                            build/windows-x86_64/: axis-mocap.exe, unit_tests.exe)
#   scons toolchain=zig cli godot            release builds with zig (PyPI ziglang): Linux x86_64
#                                            against glibc 2.28, static libc++ (in build/zig-linux-x86_64/)
#   scons toolchain=zig arch=arm64 cli godot      ... Linux arm64 (build/zig-linux-arm64/)
#   scons toolchain=zig platform=macos cli godot  macOS 11+ universal (arm64 + x86_64, llvm-lipo;
#                                            build/zig-macos-universal/cli/axis-mocap), no Apple SDK
#   scons package        dist/axis_mocap-<version>.zip (tools/package.py; needs the cross compilers)
#
# On Windows the host compiler is SCons' default (MSVC when installed); `use_mingw=yes` picks MinGW,
# as it does for godot-cpp. GLM and doctest are the system's when the compiler finds them, else
# the pinned submodules thirdparty/glm and thirdparty/doctest (git submodule update --init ...).
#
# GDExtension options are godot-cpp's own: target, platform, arch, dev_build, use_mingw, ...
import os
import sys

core_vars = Variables(None, ARGUMENTS)
core_vars.Add("sanitize", "Comma-separated sanitizers for the core build (address, undefined, thread)", "")
core_vars.Add(BoolVariable("core_debug", "Build the core, CLI and tests without optimisation", False))
core_vars.Add("core_cxx", "C++ compiler for the engine-free core build (default: $CXX, else SCons' choice)", os.environ.get("CXX", ""))
core_vars.Add(EnumVariable("core_platform", "Build the core, CLI and tests for this host, or cross-build them for Windows with mingw-w64", "host", allowed_values=("host", "windows")))
core_vars.Add(BoolVariable("use_mingw", "On a Windows host, build with MinGW instead of MSVC", False))
core_vars.Add(EnumVariable("toolchain", "native: the host's compiler (development); zig: the release builds for platform=linux|macos, arch=x86_64|arm64 (site_scons/zig_toolchain.py)", "native", allowed_values=("native", "zig")))
core_vars.Add("zig", "Path of the zig executable (default: $ZIG, zig on PATH, else python3's ziglang module)", "")

host_windows = sys.platform == "win32"
cross_windows = ARGUMENTS.get("core_platform", "host") == "windows" and not host_windows
tools = ["mingw"] if (host_windows and ARGUMENTS.get("use_mingw", "no") in ("yes", "true", "1")) else ["default"]
core_env = Environment(variables=core_vars, ENV=os.environ, tools=tools)
Help(core_vars.GenerateHelpText(core_env))
if core_env["core_cxx"]:
    core_env["CXX"] = core_env["core_cxx"]
if cross_windows:
    # The -posix variant has std::thread and std::mutex (GCC 12's win32 thread model has not).
    for key, tool in (("CXX", "g++"), ("CC", "gcc"), ("AR", "ar"), ("RANLIB", "ranlib")):
        name = "x86_64-w64-mingw32-" + tool
        core_env[key] = name + "-posix" if core_env.WhereIs(name + "-posix") else name
    core_env["LINK"] = core_env["CXX"]
    core_env["PROGSUFFIX"] = ".exe"
msvc = core_env.subst("$CXX") in ("cl", "$CC") or os.path.basename(core_env.subst("$CXX")).lower() == "cl.exe"
targets_windows = host_windows or cross_windows

sanitizers = [s for s in core_env["sanitize"].split(",") if s]
variant = "-".join(sanitizers) if sanitizers else ("debug" if core_env["core_debug"] else "release")
if sanitizers == ["address", "undefined"]:
    variant = "asan-ubsan"
elif sanitizers == ["thread"]:
    variant = "tsan"
if cross_windows:
    variant = "windows-x86_64"
build_root = "build/" + variant

# toolchain=zig: the release builds, one slice per architecture (macOS: both, combined by lipo).
use_zig = core_env["toolchain"] == "zig"
zig = None
if use_zig:
    import zig_toolchain

    zig = zig_toolchain.require(core_env, core_env["zig"])
    zig_platform, zig_arches = zig_toolchain.slices(ARGUMENTS)
    if sanitizers or cross_windows:
        print("axis_mocap: toolchain=zig makes release builds (no sanitize=, no core_platform=windows)")
        Exit(1)


# Header-only third-party libraries: the system's copy when the compiler finds it, else the
# pinned submodule (git submodule update --init thirdparty/<name>).
THIRD_PARTY = {"glm": "glm/glm.hpp", "doctest": "doctest/doctest.h"}


def third_party_include(env, cross, name):
    """[] when the compiler finds the system's `name`, else the submodule's include folder.

    A cross compiler must not search the build machine's /usr/include: it takes the submodule
    when it is checked out, else a folder holding a link to the system's copy of that library.
    """
    header = THIRD_PARTY[name]
    submodule = os.path.join(Dir("#").abspath, "thirdparty", name)
    have_submodule = os.path.isfile(os.path.join(submodule, header))
    if cross:
        if have_submodule:
            return [submodule]
        shim = os.path.join(Dir("#").abspath, "build", "cross-include", name)
        system = "/usr/include/" + os.path.dirname(header)
        if not os.path.lexists(os.path.join(shim, os.path.dirname(header))) and os.path.isdir(system):
            os.makedirs(shim, exist_ok=True)
            os.symlink(system, os.path.join(shim, os.path.dirname(header)))
        return [shim]
    if env.GetOption("help") or env.GetOption("clean"):
        return []
    conf = env.Configure(conf_dir="#build/sconf_temp", log_file="#build/config.log")
    found = conf.CheckCXXHeader(header)
    conf.Finish()
    if found:
        return []
    if have_submodule:
        return [submodule]
    print("axis_mocap: %s not found; fetch the pinned copy with: git submodule update --init thirdparty/%s"
          % (name, name))
    Exit(1)


def glm_include(env, cross):
    return third_party_include(env, cross, "glm")


core_env.Append(CPPPATH=["#src"] + glm_include(core_env, cross_windows or use_zig))
core_env.Append(CPPDEFINES=["GLM_FORCE_CXX17", "GLM_ENABLE_EXPERIMENTAL"])
if msvc:
    core_env.Append(CXXFLAGS=["/std:c++17", "/EHsc", "/W3", "/utf-8", "/O2" if variant == "release" else "/Od", "/Zi"])
    core_env.Append(CPPDEFINES=["NOMINMAX", "_CRT_SECURE_NO_WARNINGS"])
else:
    core_env.Append(CXXFLAGS=["-std=c++17", "-Wall", "-Wextra", "-Wno-unused-parameter"])
    if core_env["core_debug"] or sanitizers:
        core_env.Append(CXXFLAGS=["-O1", "-g", "-fno-omit-frame-pointer"])
    else:
        core_env.Append(CXXFLAGS=["-O2", "-g"])
if sanitizers:
    flags = ["-fsanitize=" + ",".join(sanitizers)]
    if "undefined" in sanitizers:
        flags.append("-fno-sanitize-recover=undefined")
    core_env.Append(CXXFLAGS=flags, LINKFLAGS=flags)
if targets_windows:
    core_env.Append(LIBS=["ws2_32"])
    if not msvc:
        # One self-contained .exe: no libstdc++/winpthread DLLs to ship next to it.
        core_env.Append(LINKFLAGS=["-static"])
else:
    core_env.Append(LIBS=["pthread"])
if "SCONS_CACHE" in os.environ:
    CacheDir(os.environ["SCONS_CACHE"])

Export("core_env", "build_root", "glm_include", "third_party_include", "cross_windows", "use_zig", "zig")
if use_zig:
    # The core and the CLI per slice; the unit tests are the native build's (scons tests).
    slices = []
    for arch in zig_arches:
        slice_env = core_env.Clone()
        zig_toolchain.apply(slice_env, zig_platform, arch, zig)
        root = "build/zig-%s-%s" % (zig_platform, arch)
        lib = SConscript("src/core/SCsub", variant_dir=root + "/core", duplicate=0, exports={"core_env": slice_env})
        prog = SConscript("src/cli/SCsub", variant_dir=root + "/cli", duplicate=0,
                          exports={"core_env": slice_env, "core_targets": lib, "build_root": root})
        slices.append((lib, prog))
    core_targets = slices[0][0]
    cli = [prog for _, prog in slices]
    if zig_platform == "macos" and len(zig_arches) > 1:
        cli = zig_toolchain.universal(core_env, "#build/zig-macos-universal/cli/axis-mocap", cli)
    core_env.Alias("core", [lib["lib"] for lib, _ in slices])
    core_env.Alias("cli", cli)
    Export("core_targets")
    tests = {"all": []}
else:
    core_targets = SConscript("src/core/SCsub", variant_dir=build_root + "/core", duplicate=0)
    Export("core_targets")
    cli = SConscript("src/cli/SCsub", variant_dir=build_root + "/cli", duplicate=0)
    tests = SConscript("tests/SCsub", variant_dir=build_root + "/tests", duplicate=0)

    core_env.Alias("core", core_targets["lib"])
    core_env.Alias("cli", cli)
    core_env.Alias("tests", [cli] + tests["all"])
    core_env.Alias("test", core_env.Command("test-run-" + variant, tests["unit"], "$SOURCE"))
    core_env.AlwaysBuild("test-run-" + variant)

fuzz = SConscript("tests/fuzz/SCsub", variant_dir="build/fuzz", duplicate=0)
core_env.Alias("fuzz", fuzz)

# The release zip: tools/package.py runs the scons builds of every variant, then zips them.
package = core_env.Command("package-zip", [], '"%s" tools/package.py' % sys.executable)
core_env.AlwaysBuild(package)
core_env.Alias("package", package)

engine_free_goals = {"core", "cli", "tests", "test", "fuzz", "package"}
wants_godot = not COMMAND_LINE_TARGETS or not set(COMMAND_LINE_TARGETS) <= engine_free_goals
if wants_godot:
    if os.path.isfile("godot-cpp/SConstruct"):
        SConscript("src/godot/SCsub")
    else:
        print("axis_mocap: godot-cpp/ is not checked out, so the GDExtension is skipped "
              "(fetch it with: git submodule update --init godot-cpp)")

Default([cli] + tests["all"])
