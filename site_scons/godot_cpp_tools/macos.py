# godot-cpp's platform tool for macOS, used with `toolchain=zig` (src/godot/SCsub passes this folder
# as godot-cpp's custom_tools): godot-cpp's own macos.py needs Apple's clang or OSXCross. This one
# builds one slice (arch=arm64 or x86_64) with zig for macOS 11+, without an Apple SDK; the SCsub
# combines the slices with llvm-lipo. The flags are godot-cpp's (common_compiler_flags).
import common_compiler_flags
import zig_toolchain


def options(opts):
    pass


def exists(env):
    return zig_toolchain.find_zig() is not None


def generate(env):
    if env["arch"] not in zig_toolchain.ARCHES:
        print("toolchain=zig builds one macOS slice per arch (%s), not %s" % (", ".join(zig_toolchain.ARCHES), env["arch"]))
        env.Exit(1)
    zig_toolchain.apply(env, "macos", env["arch"], zig_toolchain.find_zig())
    env.Append(CPPDEFINES=["MACOS_ENABLED", "UNIX_ENABLED"])
    if env["lto"] == "auto":
        env["lto"] = "none"
    common_compiler_flags.generate(env)
