#!/usr/bin/env python
# axis_mocap build.
#
#   scons tests          engine-free core, CLI and unit tests (no godot-cpp needed)
#   scons test           build and run the unit tests
#   scons                the above, plus the GDExtension when godot-cpp/ is checked out
#   scons sanitize=address,undefined tests   ASan/UBSan build (in build/asan-ubsan/)
#   scons sanitize=thread tests              TSan build (in build/tsan/)
#   scons fuzz           libFuzzer targets (clang)
#
# GDExtension options are godot-cpp's own: target, platform, arch, dev_build, use_mingw, ...
import os
import sys

core_vars = Variables(None, ARGUMENTS)
core_vars.Add("sanitize", "Comma-separated sanitizers for the core build (address, undefined, thread)", "")
core_vars.Add(BoolVariable("core_debug", "Build the core, CLI and tests without optimisation", False))
core_vars.Add("core_cxx", "C++ compiler for the engine-free core build", os.environ.get("CXX", "g++"))

core_env = Environment(variables=core_vars, ENV=os.environ)
Help(core_vars.GenerateHelpText(core_env))

sanitizers = [s for s in core_env["sanitize"].split(",") if s]
variant = "-".join(sanitizers) if sanitizers else ("debug" if core_env["core_debug"] else "release")
if sanitizers == ["address", "undefined"]:
    variant = "asan-ubsan"
elif sanitizers == ["thread"]:
    variant = "tsan"
build_root = "build/" + variant

core_env["CXX"] = core_env["core_cxx"]
core_env.Append(CPPPATH=["#src"], CXXFLAGS=["-std=c++17", "-Wall", "-Wextra", "-Wno-unused-parameter"])
core_env.Append(CPPDEFINES=["GLM_FORCE_CXX17", "GLM_ENABLE_EXPERIMENTAL"])
if core_env["core_debug"] or sanitizers:
    core_env.Append(CXXFLAGS=["-O1", "-g", "-fno-omit-frame-pointer"])
else:
    core_env.Append(CXXFLAGS=["-O2", "-g"])
if sanitizers:
    flags = ["-fsanitize=" + ",".join(sanitizers)]
    if "undefined" in sanitizers:
        flags.append("-fno-sanitize-recover=undefined")
    core_env.Append(CXXFLAGS=flags, LINKFLAGS=flags)
core_env.Append(LIBS=["pthread"])
if "SCONS_CACHE" in os.environ:
    CacheDir(os.environ["SCONS_CACHE"])

Export("core_env", "build_root")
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

engine_free_goals = {"core", "cli", "tests", "test", "fuzz"}
wants_godot = not COMMAND_LINE_TARGETS or not set(COMMAND_LINE_TARGETS) <= engine_free_goals
if wants_godot:
    if os.path.isfile("godot-cpp/SConstruct"):
        SConscript("src/godot/SCsub")
    else:
        print("axis_mocap: godot-cpp/ is not checked out, so the GDExtension is skipped "
              "(fetch it with: git submodule update --init godot-cpp)")

Default([cli] + tests["all"])
