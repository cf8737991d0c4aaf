#!/usr/bin/env python3
"""Check that plugin.cfg, CHANGELOG.md's newest entry and `bin/axis-mocap --version` (when it is
built and knows the option) carry src/core/version.h's version.

Exit 0 and print "version x.y.z: ... agree", else exit 1 naming each place that disagrees.
`--fix` rewrites plugin.cfg's version line (the changelog needs words).
"""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from version import REPO, version  # noqa: E402

PLUGIN_CFG = os.path.join(REPO, "addons", "axis_mocap", "plugin.cfg")
CHANGELOG = os.path.join(REPO, "CHANGELOG.md")


def main():
    want = version()
    errors = []
    with open(PLUGIN_CFG, encoding="utf-8") as f:
        cfg = f.read()
    found = re.search(r'^version="([^"]*)"', cfg, re.M)
    if not found or found.group(1) != want:
        if "--fix" in sys.argv and found:
            with open(PLUGIN_CFG, "w", encoding="utf-8") as f:
                f.write(cfg[: found.start(1)] + want + cfg[found.end(1) :])
        else:
            errors.append("addons/axis_mocap/plugin.cfg has version=%r, want %r"
                          % (found.group(1) if found else None, want))
    with open(CHANGELOG, encoding="utf-8") as f:
        newest = re.search(r"^## \[?([0-9][^\] ]*)", f.read(), re.M)
    if not newest or newest.group(1) != want:
        errors.append("CHANGELOG.md's newest entry is %r, want a '## %s' section first"
                      % (newest.group(1) if newest else None, want))
    agree = ["plugin.cfg", "CHANGELOG.md"]
    cli = os.path.join(REPO, "bin", "axis-mocap")
    if os.path.isfile(cli):
        res = subprocess.run([cli, "--version"], capture_output=True, timeout=30)
        if res.returncode == 0:
            if want not in res.stdout.decode(errors="replace"):
                errors.append("axis-mocap --version prints %r, want %r" % (res.stdout.decode().strip(), want))
            agree.append("axis-mocap --version")
        else:
            print("note: bin/axis-mocap has no --version yet, so it is not compared")
    for e in errors:
        print("FAILED: " + e)
    if not errors:
        print("version %s: %s agree" % (want, ", ".join(agree)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
