#!/usr/bin/env python3
"""The folders of src/core form a stack: a file may include its own folder and any lower level,
never a higher level nor another folder of its own level. This script is the one home of that
stack; CI runs it (tests/run_all.sh) and so does tests/tools/test_check_layers.py.

    python3 tools/check_layers.py [--root REPO]

Prints one line per include that runs up or sideways ("file:line: from -> to (include)") and
exits 1 if there is any, or if an entry of ALLOWED no longer occurs (so that list only shrinks).
"""
import argparse
import os
import re
import sys

# Level of each folder of src/core, lowest first. The files at the top of src/core (version.h)
# include nothing of the core, so everything may include them. src/godot and src/cli stand above
# all of these.
LAYERS = {
    "": -1,
    "base": 0,  # generic building blocks with no mocap meaning (clock, rings, mailbox)
    "protocol": 1,
    "io": 2,
    "remote": 2,
    "retarget": 3,
    "relay": 3,
    "net": 4,
    "record": 4,
    "xr": 4,
    "sim": 5,
    "live": 5,
}

# Pairs the levels would allow that the design still rules out: the receive thread's layer knows
# nothing of poses or retargeting (live/ poses each frame through net/frame_observer.h), so a
# change in retarget/ never reaches the socket code.
NEVER = {
    ("net", "retarget"): "posing and retargeting are live/'s, reached through net/frame_observer.h",
}

# Includes that break the stack today, each with the change that removes it:
# (including file under src/core, included file under src/core) -> reason. Empty: the stack holds.
ALLOWED = {}

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')
SOURCE_EXTENSIONS = (".h", ".hpp", ".cpp", ".cc", ".inl")


def folder_of(rel):
    """The folder of a path under src/core ("net/receiver.h" -> "net", "version.h" -> "")."""
    return rel.split("/", 1)[0] if "/" in rel else ""


def resolve(core, including, target, quoted):
    """The included file as a path under src/core, "<godot>" / "<cli>" for the layers above the
    core, or None for anything else (the standard library, GLM). Quoted includes are looked up
    next to the including file first, as the compiler does, then from src/ ("core/net/x.h")."""
    if not quoted:
        return "<godot>" if target.startswith("godot_cpp/") else None
    src = os.path.dirname(core)
    here = os.path.normpath(os.path.join(os.path.dirname(os.path.join(core, including)), target))
    path = here if os.path.isfile(here) else os.path.normpath(os.path.join(src, target))
    if not os.path.isfile(path) and target.split("/", 1)[0] not in ("core", "godot", "cli"):
        path = here  # neither exists (a typo the build reports): judged as the relative include
    rel = os.path.relpath(path, core).replace(os.sep, "/")
    if not rel.startswith("../"):
        return rel
    top = os.path.relpath(path, src).replace(os.sep, "/").split("/", 1)[0]
    return {"godot": "<godot>", "cli": "<cli>"}.get(top)


def violation(including, included):
    """Why `including` may not include `included` (paths under src/core), or None when it may."""
    if included in ("<godot>", "<cli>"):
        return "the core includes nothing above it"
    here, there = folder_of(including), folder_of(included)
    if here not in LAYERS:
        return f"{here}/ is not in the layer table (tools/check_layers.py)"
    if there not in LAYERS:
        return f"{there}/ is not in the layer table (tools/check_layers.py)"
    if (here, there) in NEVER:
        return NEVER[(here, there)]
    if here == there or LAYERS[there] < LAYERS[here]:
        return None
    return "sideways" if LAYERS[there] == LAYERS[here] else "up"


def arrow(including, included):
    """ "net -> sim": the folders of an include, "core" for the top of src/core."""
    there = included.strip("<>") if included.startswith("<") else folder_of(included) or "core"
    return f"{folder_of(including) or 'core'} -> {there}"


def includes(path):
    """(line number, quoted, included path) of each #include of a file."""
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m:
                yield number, m.group(1) == '"', m.group(2)


def check(root, allowed):
    """Lines to print for the tree at `root`, one per failure; empty when the stack holds."""
    core = os.path.join(root, "src", "core")
    failures = []
    seen = set()
    for dirpath, dirnames, filenames in os.walk(core):
        dirnames.sort()
        for name in sorted(n for n in filenames if n.endswith(SOURCE_EXTENSIONS)):
            including = os.path.relpath(os.path.join(dirpath, name), core).replace(os.sep, "/")
            for number, quoted, target in includes(os.path.join(dirpath, name)):
                included = resolve(core, including, target, quoted)
                why = violation(including, included) if included else None
                if why is None:
                    continue
                if (including, included) in allowed:
                    seen.add((including, included))
                    continue
                failures.append(f"src/core/{including}:{number}: {arrow(including, included)} ({target}: {why})")
    for including, included in sorted(set(allowed) - seen):
        failures.append(f"tools/check_layers.py: allowed {including} -> {included} no longer occurs: remove it")
    return failures


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", default=ROOT, help="repository root (default: this checkout)")
    args = parser.parse_args(argv)
    if not os.path.isdir(os.path.join(args.root, "src", "core")):
        print(f"check_layers: no src/core under {args.root}")
        return 1
    failures = check(args.root, ALLOWED)
    for line in failures:
        print(line)
    if failures:
        print(f"check_layers: {len(failures)} problem(s); the stack is LAYERS in tools/check_layers.py")
        return 1
    print(f"check_layers: src/core follows the stack ({len(ALLOWED)} allowed exceptions)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
