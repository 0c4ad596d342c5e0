#!/usr/bin/env bash
# Measures what each install of a built tree weighs (docs/EMBEDDING.md, *Installed size*):
# installs every variant into a scratch prefix and prints its size in MB (du, 10^6 bytes).
#
#   bash tools/setup/install_sizes.sh [BUILD_DIR]        # default build/
#
# Variants: the default install (`cmake --install`), the same stripped (`--strip`), the
# development files alone (headers, CMake package, GLSL, examples, docs), the shared library
# alone, the static archives (with and without debug information), and the debug information.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
[ -f "$build/CMakeCache.txt" ] || { echo "install_sizes: $build is not a configured build tree" >&2; exit 2; }
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
mb() { du -sb "$1" | awk '{printf "%.1f", $1 / 1e6}'; }
install_into() {  # $1 name, then cmake --install arguments
  local name="$1"
  shift
  cmake --install "$build" --prefix "$scratch/$name" "$@" >/dev/null
}
printf '%-44s %10s\n' "install" "MB"
row() { printf '%-44s %10s\n' "$1" "$(mb "$scratch/$2")"; }
install_into default
row "default (cmake --install)" default
for d in bin lib include share; do
  [ -d "$scratch/default/$d" ] && row "  of which $d/" "default/$d"
done
install_into stripped --strip
row "default, --strip" stripped
install_into devel --component strata_devel
row "development files (strata_devel)" devel
if grep -q '^STRATA_SHARED:BOOL=ON' "$build/CMakeCache.txt"; then
  install_into shared --component strata_shared
  row "libstrata.so (strata_shared)" shared
  install_into shared_stripped --component strata_shared --strip
  row "libstrata.so, --strip" shared_stripped
fi
install_into static --component strata_static
row "static archives (strata_static)" static
# cmake --install --strip leaves archives alone (stripping would drop their symbol tables):
# their size without debug information is measured with strip --strip-debug.
install_into static_nodebug --component strata_static
find "$scratch/static_nodebug" -name '*.a' -exec strip --strip-debug {} +
row "static archives, strip --strip-debug" static_nodebug
install_into debug --component strata_debug
[ -d "$scratch/debug" ] && row "debug information (strata_debug)" debug
exit 0
