#!/usr/bin/env bash
# Configures and builds strata into build/ (Release with debug info), 2 parallel jobs.
# Uses ccache when it is installed (worktrees of one checkout share its cache).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${STRATA_BUILD_DIR:-$root/build}"
gen=()
command -v ninja >/dev/null && gen=(-G Ninja)
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(dirname "$root")}" CCACHE_NOHASHDIR=1
fi
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" "${gen[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
else
  cmake -S "$root" -B "$build" "$@" >/dev/null
fi
# STRATA_BUILD_TARGET: build only that target (e.g. vkbench) instead of everything.
cmake --build "$build" -j "${STRATA_JOBS:-2}" ${STRATA_BUILD_TARGET:+--target "$STRATA_BUILD_TARGET"}
