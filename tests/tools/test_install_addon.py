"""tools/install_addon.py: the copies of the addon that replace the old committed symlinks."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import install_addon  # noqa: E402


def project(tmp_path):
    p = tmp_path / "proj"
    p.mkdir()
    (p / "project.godot").write_text("config_version=5\n")
    return p


def test_copy_mirrors_the_addon_and_lists_the_extension(tmp_path):
    p = project(tmp_path)
    install_addon.install(str(p))
    dst = p / "addons" / "axis_mocap"
    for root, _, files in os.walk(install_addon.ADDON):
        for name in files:
            rel = os.path.relpath(os.path.join(root, name), install_addon.ADDON)
            with open(os.path.join(root, name), "rb") as a, open(dst / rel, "rb") as b:
                assert a.read() == b.read(), rel
    assert not os.path.islink(dst)
    lines = (p / ".godot" / "extension_list.cfg").read_text().split()
    assert lines == [install_addon.GDEXTENSION]
    install_addon.install(str(p))  # again: listed once, nothing else changes
    assert (p / ".godot" / "extension_list.cfg").read_text().split() == lines


def test_stale_files_go_godot_imports_stay_and_a_symlink_is_replaced(tmp_path):
    p = project(tmp_path)
    (p / "addons").mkdir()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "keep.txt").write_text("not ours")
    os.symlink(elsewhere, p / "addons" / "axis_mocap")  # what an old checkout has
    install_addon.install(str(p))
    dst = p / "addons" / "axis_mocap"
    assert not os.path.islink(dst) and (dst / "plugin.cfg").is_file()
    assert (elsewhere / "keep.txt").read_text() == "not ours", "the symlink's target must not be touched"
    (dst / "editor" / "removed_since.gd").write_text("stale")
    (dst / "icons" / "NotInTheSource.svg.import").write_text("godot's")
    (dst / "plugin.cfg").write_text("edited in the copy")
    install_addon.install(str(p))
    assert not (dst / "editor" / "removed_since.gd").exists()
    assert (dst / "icons" / "NotInTheSource.svg.import").read_text() == "godot's"
    with open(os.path.join(install_addon.ADDON, "plugin.cfg")) as f:
        assert (dst / "plugin.cfg").read_text() == f.read()
