#!/usr/bin/env bash
# Command (1) of the README: install, build, and run vkbench on the built-in default scene,
# the Z-buffer, the A-buffers and the k-buffers side by side (k = 8). Prints the results
# tables and writes out/vkbench.json, out/default_<method>.png (with _diff.png against the
# reference), the compiled graphs out/<method>.dot and the SVG charts (drawn with matplotlib:
# README "Charts"). Extra arguments go to vkbench and override these, since a repeated option
# keeps its last value (e.g. --methods zbuffer --size 640x480).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bash "$root/tools/setup/deps.sh"
bash "$root/tools/setup/build.sh"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$root/build/xdg}"
mkdir -p "$XDG_RUNTIME_DIR" "$root/out"
"${STRATA_BUILD_DIR:-$root/build}/tools/vkbench/vkbench" --scene builtin:default \
  --methods zbuffer,ab_fixed,ab_linked,ab_prefix,sbuffer,kplus_array,kplus_heap,kplus_sb,kb_mdt,f2b,dual,f2b_ll,bun_ll --k 8 \
  --json "$root/out/vkbench.json" --png "$root/out" --dot "$root/out" --charts "$root/out" "$@"
