#!/usr/bin/env bash
# Command (1) of the README: install, build, and run vkbench on the built-in default scene.
# Prints the results table and writes out/vkbench.json, out/default_<method>.png and the
# compiled graph as out/<method>.dot. Extra arguments go to vkbench.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bash "$root/tools/setup/deps.sh"
bash "$root/tools/setup/build.sh"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$root/build/xdg}"
mkdir -p "$XDG_RUNTIME_DIR" "$root/out"
"${STRATA_BUILD_DIR:-$root/build}/tools/vkbench/vkbench" --scene builtin:default \
  --json "$root/out/vkbench.json" --png "$root/out" --dot "$root/out" "$@"
