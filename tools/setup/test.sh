#!/usr/bin/env bash
# Command (2) of the README: install, build, and run the whole test suite (unit, gpu with
# validation on, image diffs, data tests when ../shared/data exists, and the embedding test).
# Extra arguments go to ctest, e.g. `-L unit` for the fast CPU subset.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bash "$root/tools/setup/deps.sh"
bash "$root/tools/setup/build.sh"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$root/build/xdg}"
mkdir -p "$XDG_RUNTIME_DIR"
ctest --test-dir "${STRATA_BUILD_DIR:-$root/build}" -j 2 --output-on-failure "$@"
