#!/usr/bin/env python3
"""Install (copy) addons/axis_mocap, with the libraries built into its bin/, into Godot projects.

    tools/install_addon.py [PROJECT_DIR ...]     default: demo_project tests/godot/project

The repository holds no symlinks (Git for Windows checks them out as text files), so each project
gets a copy, which .gitignore leaves out. The copy mirrors the source: files removed from the
addon disappear from it, but Godot's own *.import files stay. It also writes the project's
.godot/extension_list.cfg, which `godot --path <project>` needs to load the extension without an
editor import pass. For tests/godot/project it mirrors tests/godot/tests into project/tests too.
"""
import os
import shutil
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ADDON = os.path.join(REPO, "addons", "axis_mocap")
GDEXTENSION = "res://addons/axis_mocap/axis_mocap.gdextension"
DEFAULT_PROJECTS = ["demo_project", os.path.join("tests", "godot", "project")]


def mirror(src, dst, keep_suffixes=(".import",)):
    """Make dst a copy of src; unchanged files (same size and mtime) are not copied again."""
    if os.path.islink(dst):  # an old checkout's symlink: replace it, never follow it
        os.unlink(dst)
    wanted = set()
    for root, dirs, files in os.walk(src):
        rel = os.path.relpath(root, src)
        out_dir = os.path.normpath(os.path.join(dst, rel))
        os.makedirs(out_dir, exist_ok=True)
        wanted.add(out_dir)
        for name in files:
            s, d = os.path.join(root, name), os.path.join(out_dir, name)
            wanted.add(d)
            st = os.stat(s)
            if os.path.isfile(d) and not os.path.islink(d):
                dt = os.stat(d)
                if dt.st_size == st.st_size and int(dt.st_mtime) == int(st.st_mtime):
                    continue
            if os.path.lexists(d):
                os.unlink(d)
            shutil.copy2(s, d)
    for root, dirs, files in os.walk(dst, topdown=False):
        for name in files:
            path = os.path.join(root, name)
            if path not in wanted and not name.endswith(keep_suffixes):
                os.unlink(path)
        if root not in wanted and not os.listdir(root):
            os.rmdir(root)


def write_extension_list(project):
    cfg = os.path.join(project, ".godot", "extension_list.cfg")
    lines = []
    if os.path.isfile(cfg):
        with open(cfg, encoding="utf-8") as f:
            lines = [line.strip() for line in f if line.strip()]
    if GDEXTENSION not in lines:
        os.makedirs(os.path.dirname(cfg), exist_ok=True)
        with open(cfg, "w", encoding="utf-8") as f:
            f.write("\n".join(lines + [GDEXTENSION]) + "\n")


def install(project):
    project = os.path.join(REPO, project) if not os.path.isabs(project) else project
    if not os.path.isfile(os.path.join(project, "project.godot")):
        sys.exit("install_addon: %s has no project.godot" % project)
    mirror(ADDON, os.path.join(project, "addons", "axis_mocap"))
    write_extension_list(project)
    if os.path.samefile(project, os.path.join(REPO, "tests", "godot", "project")):
        mirror(os.path.join(REPO, "tests", "godot", "tests"), os.path.join(project, "tests"))


if __name__ == "__main__":
    for p in sys.argv[1:] or DEFAULT_PROJECTS:
        install(p)
