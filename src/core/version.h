// The release version of axis_mocap: the one home of the number that plugin.cfg, the CLI's
// `--version`, the release package's name and CHANGELOG.md's newest entry carry
// (tools/version.py reads it; tools/check_version.py checks that the others agree).
#pragma once

#define AXIS_MOCAP_VERSION "0.5.0"
