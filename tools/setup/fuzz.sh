#!/usr/bin/env bash
# Builds the libFuzzer targets of the loaders with clang (ASan + UBSan, STRATA_FUZZ=ON) into
# build-fuzz/ and runs each for a fixed budget, one after the other.
#
#   bash tools/setup/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     # default 60 s, all targets
#   targets: obj ply gltf scene anim
#
# Seeds: the project's assets, the broken and the small valid models of the Debian package
# assimp-testmodels, a few hand-made inputs, and every earlier finding kept under
# tests/fuzz/regressions/<target>/. The growing corpus stays in build-fuzz/corpus/<target>/.
# A finding (crash, sanitizer report, uncaught exception, allocation over 1 GiB, a run over
# 10 s) is copied to tests/fuzz/regressions/<target>/ and the script exits 1; the unit test
# fuzz_replay.<target> replays those files through the normal build from then on.
# Prints one line per target: seconds, executions, corpus size, findings.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${STRATA_FUZZ_BUILD_DIR:-$root/build-fuzz}"
budget="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(obj ply gltf scene anim)
cxx="${STRATA_FUZZ_CXX:-clang++-14}"
command -v "$cxx" >/dev/null || { echo "fuzz: $cxx not found (apt-get install clang-14 libfuzzer-14-dev)" >&2; exit 2; }

gen=()
command -v ninja >/dev/null && gen=(-G Ninja)
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" "${gen[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER="$cxx" -DSTRATA_FUZZ=ON >/dev/null
fi
# STRATA_FUZZ_NO_BUILD=1: run the targets as built (e.g. while the sources are being edited).
[ -n "${STRATA_FUZZ_NO_BUILD:-}" ] ||
  cmake --build "$build" -j "${STRATA_JOBS:-2}" --target $(printf 'fuzz_%s ' "${targets[@]}") >/dev/null

assimp=/usr/share/assimp/models
seeds_for() {  # $1 target, $2 seed dir
  local t="$1" d="$2"
  rm -rf "$d"
  mkdir -p "$d"
  local reg="$root/tests/fuzz/regressions/$t"
  [ -d "$reg" ] && cp "$reg"/* "$d"/ 2>/dev/null || true
  local seeds="$root/tests/fuzz/seeds/$t"
  [ -d "$seeds" ] && cp "$seeds"/* "$d"/ 2>/dev/null || true
  local i=0
  copy() { while IFS= read -r f; do cp "$f" "$d/seed_$((i++))_$(basename "$f")"; done; }
  case "$t" in
    obj) [ -d "$assimp" ] && find "$assimp" -iname '*.obj' -size -64k | copy
      find "$root/../shared/data/anim" -maxdepth 1 -name '*.obj' -size -64k 2>/dev/null | copy ;;
    ply) [ -d "$assimp" ] && find "$assimp" -iname '*.ply' -size -64k | copy ;;
    gltf) [ -d "$assimp" ] && find "$assimp" \( -iname '*.gltf' -o -iname '*.glb' \) -size -128k | copy ;;
    scene) find "$root/assets/scenes" -name '*.json' | copy ;;
    anim) [ -d "$assimp" ] && grep -lr --include='*.gltf' '"animations"' "$assimp" 2>/dev/null | head -40 | copy
      [ -d "$assimp" ] && find "$assimp" -iname '*.glb' -size -128k | copy ;;
  esac
}

status=0
mkdir -p "$build/corpus" "$build/artifacts" "$build/logs"
export STRATA_FUZZ_TMP="${STRATA_FUZZ_TMP:-/tmp}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  art="$build/artifacts/$t"
  seeddir="$build/seeds/$t"
  mkdir -p "$corpus" "$art"
  seeds_for "$t" "$seeddir"
  log="$build/logs/$t.log"
  set +e
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$budget" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$art/" "$corpus" "$seeddir" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
  secs=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o '[0-9]* second' | grep -o '[0-9]*' | tail -1 || true)
  found=$(find "$art" -type f | wc -l)
  echo "fuzz $t: budget ${budget}s, ${secs:-?} s, ${execs:-?} executions, corpus $(ls "$corpus" | wc -l), findings $found (rc $rc)"
  if [ "$found" -gt 0 ] || [ $rc -ne 0 ]; then
    status=1
    mkdir -p "$root/tests/fuzz/regressions/$t"
    find "$art" -type f -exec mv {} "$root/tests/fuzz/regressions/$t/" \;
    echo "fuzz $t: finding(s) kept in tests/fuzz/regressions/$t/ (log: $log)" >&2
    grep -m3 -E 'ERROR|runtime error|terminate|SUMMARY' "$log" >&2 || true
  fi
done
exit $status
