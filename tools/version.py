#!/usr/bin/env python3
"""Print (or, imported, return) the release version from src/core/version.h, its one home."""
import os
import re
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def version(repo=REPO):
    with open(os.path.join(repo, "src", "core", "version.h"), encoding="utf-8") as f:
        match = re.search(r'^#define AXIS_MOCAP_VERSION "([0-9]+\.[0-9]+\.[0-9]+[^"]*)"', f.read(), re.M)
    if not match:
        sys.exit("src/core/version.h: no AXIS_MOCAP_VERSION \"x.y.z\" line")
    return match.group(1)


if __name__ == "__main__":
    print(version())
