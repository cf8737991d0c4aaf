"""tools/check_layers.py: the stack of src/core's folders, on temporary trees and on this one."""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import check_layers  # noqa: E402

SCRIPT = os.path.join(ROOT, "tools", "check_layers.py")


def tree(tmp_path, files):
    """A repository with src/core/<path> for each entry of `files` (path -> text)."""
    for rel, text in files.items():
        path = tmp_path / "src" / "core" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return str(tmp_path)


def run(root):
    return subprocess.run([sys.executable, SCRIPT, "--root", root], capture_output=True, text=True)


def test_the_real_tree_follows_the_stack():
    r = run(ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "follows the stack" in r.stdout


def test_downward_and_same_folder_includes_pass(tmp_path):
    root = tree(
        tmp_path,
        {
            "base/clock.h": "#pragma once\n#include <cstdint>\n",
            "protocol/framer.h": '#include "core/base/clock.h"\n#include "frame_kind.h"\n',
            "protocol/frame_kind.h": "#pragma once\n",
            "net/receiver.cpp": '#include "core/protocol/framer.h"\n#include "../io/capture_file.h"\n',
            "io/capture_file.h": '#include "core/protocol/frame_kind.h"\n#include <glm/glm.hpp>\n',
        },
    )
    assert check_layers.check(root, {}) == []


def test_an_upward_include_fails_with_file_line_and_folders(tmp_path):
    root = tree(
        tmp_path,
        {
            "protocol/framer.cpp": '#include "framer.h"\n\n#include "core/remote/remote_message.h"\n',
            "protocol/framer.h": "#pragma once\n",
            "remote/remote_message.h": "#pragma once\n",
        },
    )
    assert check_layers.check(root, {}) == [
        "src/core/protocol/framer.cpp:3: protocol -> remote (core/remote/remote_message.h: up)"
    ]
    r = run(root)
    assert r.returncode == 1
    assert r.stdout.startswith("src/core/protocol/framer.cpp:3: protocol -> remote")


def test_net_never_includes_retarget_though_it_stands_above_it(tmp_path):
    root = tree(
        tmp_path,
        {
            "net/frame_pipeline.cpp": '#include "core/relay/relay_outbox.h"\n#include "core/retarget/source_pose.h"\n',
            "relay/relay_outbox.h": "#pragma once\n",
            "retarget/source_pose.h": "#pragma once\n",
            "record/take.h": '#include "core/retarget/source_pose.h"\n',
        },
    )
    failures = check_layers.check(root, {})
    assert len(failures) == 1
    assert failures[0].startswith("src/core/net/frame_pipeline.cpp:2: net -> retarget (core/retarget/source_pose.h: ")
    assert "frame_observer" in failures[0]


def test_a_sideways_and_a_relative_upward_include_fail(tmp_path):
    root = tree(
        tmp_path,
        {
            "io/writer.cpp": '#include "../remote/json.h"\n',  # io and remote share a level
            "remote/json.h": "#pragma once\n",
            "relay/outbox.cpp": '  #  include "../net/receiver_config.h"\n',
            "net/receiver_config.h": "#pragma once\n",
        },
    )
    assert check_layers.check(root, {}) == [
        "src/core/io/writer.cpp:1: io -> remote (../remote/json.h: sideways)",
        "src/core/relay/outbox.cpp:1: relay -> net (../net/receiver_config.h: up)",
    ]


def test_an_include_of_a_missing_file_is_judged_by_its_path(tmp_path):
    root = tree(tmp_path, {"protocol/framer.cpp": '#include "../net/gone.h"\n#include "core/sim/gone.h"\n'})
    assert check_layers.check(root, {}) == [
        "src/core/protocol/framer.cpp:1: protocol -> net (../net/gone.h: up)",
        "src/core/protocol/framer.cpp:2: protocol -> sim (core/sim/gone.h: up)",
    ]


def test_the_top_of_the_core_is_below_every_folder(tmp_path):
    root = tree(
        tmp_path,
        {
            "version.h": "#pragma once\n",
            "base/clock.h": '#include "core/version.h"\n',
            "sim/simulator.cpp": '#include "../version.h"\n',
        },
    )
    assert check_layers.check(root, {}) == []
    (tmp_path / "src" / "core" / "version.h").write_text('#include "base/clock.h"\n')
    assert check_layers.check(root, {}) == ["src/core/version.h:1: core -> base (base/clock.h: up)"]


def test_the_core_includes_neither_godot_nor_the_cli(tmp_path):
    root = tree(
        tmp_path,
        {
            "net/receiver.cpp": "#include <godot_cpp/classes/node.hpp>\n",
            "sim/simulator.cpp": '#include "cli/options.h"\n',
        },
    )
    failures = check_layers.check(root, {})
    assert len(failures) == 2, failures
    assert failures[0].startswith("src/core/net/receiver.cpp:1: net -> godot")
    assert failures[1].startswith("src/core/sim/simulator.cpp:1: sim -> cli")


def test_a_folder_missing_from_the_table_fails(tmp_path):
    root = tree(tmp_path, {"extra/thing.cpp": '#include "core/base/clock.h"\n', "base/clock.h": ""})
    failures = check_layers.check(root, {})
    assert failures == [
        "src/core/extra/thing.cpp:1: extra -> base (core/base/clock.h: extra/ is not in the layer table "
        "(tools/check_layers.py))"
    ]


def test_an_allowed_include_passes_and_a_stale_allowance_fails(tmp_path):
    files = {"remote/channel.cpp": '#include "core/net/frame_info.h"\n', "net/frame_info.h": ""}
    allowed = {("remote/channel.cpp", "net/frame_info.h"): "clock pending"}
    assert check_layers.check(tree(tmp_path, files), allowed) == []
    (tmp_path / "src" / "core" / "remote" / "channel.cpp").write_text('#include "core/base/clock.h"\n')
    (tmp_path / "src" / "core" / "base").mkdir()
    (tmp_path / "src" / "core" / "base" / "clock.h").write_text("")
    assert check_layers.check(str(tmp_path), allowed) == [
        "tools/check_layers.py: allowed remote/channel.cpp -> net/frame_info.h no longer occurs: remove it"
    ]


def test_every_allowance_gives_its_reason():
    for key, reason in check_layers.ALLOWED.items():
        assert "issue" in reason, key
