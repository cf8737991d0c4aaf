#!/usr/bin/env bash
# Formatting, enforced by tests/run_all.sh:
#   - C++ (every tracked *.cpp/*.h outside godot-cpp and thirdparty): clang-format with .clang-format;
#   - GDScript of the addon (addons/axis_mocap/**/*.gd): gdformat (line length 120) and gdlint
#     (gdlintrc); gdtoolkit comes from PyPI: pip install "gdtoolkit==4.*".
#
#   tools/check_format.sh          check; lists what is off, exits 1 if anything is
#   tools/check_format.sh --fix    rewrite in place (clang-format -i, gdformat); gdlint's
#                                  findings are not auto-fixable and are listed again
# A missing tool is reported as "SKIPPED: ..." and does not fail the check.
set -u
cd "$(dirname "$0")/.."
fix=0
[ "${1:-}" = --fix ] && fix=1
status=0
GD_LINE_LENGTH=120

mapfile -t cpp < <(git ls-files '*.cpp' '*.h' '*.hpp' ':!:godot-cpp/**' ':!:thirdparty/**')
mapfile -t gd < <(git ls-files 'addons/axis_mocap/*.gd')

if ! command -v clang-format >/dev/null; then
    echo "SKIPPED: clang-format not installed"
elif [ $fix = 1 ]; then
    clang-format -i "${cpp[@]}"
    echo "clang-format: formatted ${#cpp[@]} files"
else
    bad=$(for f in "${cpp[@]}"; do clang-format --dry-run "$f" 2>&1 | grep -q . && echo "$f"; done)
    if [ -n "$bad" ]; then
        echo "clang-format: $(wc -l <<<"$bad") of ${#cpp[@]} C++ files are not formatted (tools/check_format.sh --fix):"
        sed 's/^/    /' <<<"$bad"
        status=1
    else
        echo "clang-format: ${#cpp[@]} C++ files formatted"
    fi
fi

# pip may put the scripts outside PATH; the modules work wherever the package is importable.
gdformat=(gdformat) gdlint=(gdlint)
command -v gdformat >/dev/null || gdformat=(python3 -m gdtoolkit.formatter)
command -v gdlint >/dev/null || gdlint=(python3 -m gdtoolkit.linter)
if ! "${gdformat[@]}" --version >/dev/null 2>&1 || ! "${gdlint[@]}" --version >/dev/null 2>&1; then
    echo "SKIPPED: gdformat/gdlint not installed (pip install 'gdtoolkit==4.*')"
elif [ ${#gd[@]} = 0 ]; then
    echo "SKIPPED: no addon GDScript"
else
    if [ $fix = 1 ]; then
        "${gdformat[@]}" --line-length=$GD_LINE_LENGTH "${gd[@]}"
    elif ! out=$("${gdformat[@]}" --check --line-length=$GD_LINE_LENGTH "${gd[@]}" 2>&1); then
        echo "gdformat: not formatted (tools/check_format.sh --fix):"
        grep 'would reformat' <<<"$out" | sed 's/^/    /'
        status=1
    else
        echo "gdformat: ${#gd[@]} GDScript files formatted"
    fi
    if ! out=$("${gdlint[@]}" "${gd[@]}" 2>&1); then
        echo "gdlint (gdlintrc):"
        sed 's/^/    /' <<<"$out" | tail -n 40
        status=1
    else
        echo "gdlint: ${#gd[@]} GDScript files clean"
    fi
fi
exit $status
