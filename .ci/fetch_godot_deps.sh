#!/usr/bin/env bash
# Fetch what the GDExtension build needs and the snapshot may lack:
#  1. the godot-cpp submodule at the commit recorded in the superproject, checked out sparsely
#     without gdextension/extension_api*.json (some mirrors of godot-cpp lack those large blobs,
#     which makes a plain `git submodule update --init` fail);
#  2. the official Godot 4.4 extension_api.json, from the crates.io package gdextension-api
#     0.5.1 (fetched with cargo), which the SConstruct passes to godot-cpp as custom_api_file.
# Prints the API file path last. Exits non-zero, with the reason, when something is unavailable.
set -eu
cd "$(dirname "$0")/.."

fail() { echo "fetch_godot_deps: $*" >&2; exit 1; }

if [ ! -f godot-cpp/SConstruct ]; then
    command -v git >/dev/null || fail "git not found"
    url=$(git config -f .gitmodules submodule.godot-cpp.url) || fail "no godot-cpp entry in .gitmodules"
    commit=$(git rev-parse HEAD:godot-cpp) || fail "no godot-cpp gitlink in HEAD"
    echo "fetch_godot_deps: cloning $url at $commit (sparse, without extension_api*.json)"
    gitdir=$(git rev-parse --git-dir)/modules/godot-cpp
    rm -rf godot-cpp "$gitdir"
    mkdir -p "$(dirname "$gitdir")"
    git clone -q --no-checkout "$url" --separate-git-dir="$gitdir" godot-cpp || fail "cannot clone $url"
    git -C godot-cpp config core.sparseCheckout true
    printf '/*\n!/gdextension/extension_api*.json\n' >"$gitdir/info/sparse-checkout"
    git -C godot-cpp checkout -q "$commit" || fail "commit $commit not available from $url"
    git config submodule.godot-cpp.url "$url"
    git submodule absorbgitdirs godot-cpp >/dev/null 2>&1 || true
fi
[ -f godot-cpp/SConstruct ] || fail "godot-cpp/SConstruct still missing"

find_api() {
    ls -d "${CARGO_HOME:-$HOME/.cargo}"/registry/src/*/gdextension-api-0.5.1/src/4.4/extension_api.json 2>/dev/null | head -n 1
}
if [ -n "${GODOT_API_JSON:-}" ]; then
    [ -f "$GODOT_API_JSON" ] || fail "GODOT_API_JSON=$GODOT_API_JSON does not exist"
    api=$GODOT_API_JSON
elif [ -f godot-cpp/gdextension/extension_api.json ]; then
    api=godot-cpp/gdextension/extension_api.json
else
    api=$(find_api)
    if [ -z "$api" ]; then
        command -v cargo >/dev/null || fail "no extension_api.json and no cargo to fetch gdextension-api 0.5.1"
        tmp=$(mktemp -d)
        trap 'rm -rf "$tmp"' EXIT
        mkdir -p "$tmp/src"
        printf '[package]\nname = "fetch-gdextension-api"\nversion = "0.0.0"\nedition = "2021"\n\n[dependencies]\ngdextension-api = "=0.5.1"\n' >"$tmp/Cargo.toml"
        : >"$tmp/src/lib.rs"
        (cd "$tmp" && cargo fetch -q) || fail "cargo fetch of gdextension-api 0.5.1 failed"
        api=$(find_api)
        [ -n "$api" ] || fail "gdextension-api 0.5.1 fetched but src/4.4/extension_api.json not found"
    fi
fi
echo "$api"
