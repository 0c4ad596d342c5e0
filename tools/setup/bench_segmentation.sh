#!/usr/bin/env bash
# Issue 17's segmentation timings: `strata-anim segment` (default options: hierarchical
# clustering, 10 clusters per pose, h = 0.05, 0.1, 0.2) on horse-gallop and samba from
# /work/shared/data (DATA=...), RUNS runs each (default 3); prints the over-segmentation and
# p2p-cleaning wall seconds of every run and their minimum and median, with the load. Goals
# (issue 17, 2 cores): horse-gallop over-segmentation + cleaning <= 10 ms, samba <= 100 ms.
# The printed times are segmentAnimation's own laps: over-segmentation = overSegmentLevels
# (all prefix levels), p2p-cleaning = prepareCleaning + p2pClean for every h (on worker
# threads); the feature, clustering, colours and output are outside both.
# BEFORE=/path/to/strata-anim also runs that binary, alternating with this build run by run
# (interleaved, so both see the same load), and prints its figures beside.
# ANIMS="horse-gallop samba" picks the animations.
# CALLGRIND=1 also prints the load-independent instruction counts of the two steps (one
# valgrind --tool=callgrind run per step and binary, --threads 1; minutes). The toggles name
# the functions exactly (`name(*)`): a trailing `*` would also match their lambdas, whose own
# toggle turns collection off inside them.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${STRATA_BUILD_DIR:-$root/build}"
data="${DATA:-/work/shared/data}"
runs="${RUNS:-3}"
[ -x "$build/tools/anim/strata-anim" ] || bash "$root/tools/setup/build.sh" >/dev/null
bins=("$build/tools/anim/strata-anim")
names=(this)
if [ -n "${BEFORE:-}" ]; then
  [ -x "$BEFORE" ] || { echo "bench_segmentation.sh: BEFORE=$BEFORE is not an executable" >&2; exit 1; }
  bins=("$BEFORE" "${bins[0]}")
  names=(before this)
fi
stats() {  # minimum and median of the arguments
  printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1} END {printf "min %.4f median %.4f", v[1], (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2)}'
}
echo "load: $(uptime)"
for anim in ${ANIMS:-horse-gallop samba}; do
  declare -A over=() clean=() total=()
  for r in $(seq "$runs"); do
    for i in "${!bins[@]}"; do
      log=$("${bins[$i]}" segment --anim "$data/anim/$anim" 2>&1)
      o=$(sed -n 's/^ *over-segmentation: *\([0-9.]*\).*/\1/p' <<<"$log")
      c=$(sed -n 's/^ *p2p-cleaning: *\([0-9.]*\).*/\1/p' <<<"$log")
      over[$i]+="$o "; clean[$i]+="$c "; total[$i]+="$(echo "$o + $c" | bc -l) "
      echo "$anim run $r ${names[$i]}: over-segmentation $o s, p2p-cleaning $c s ($(sed -n 's/^ *p2p-cleaning: *[0-9.]* \(.*\)/\1/p' <<<"$log"))"
    done
  done
  for i in "${!bins[@]}"; do
    # shellcheck disable=SC2086
    echo "$anim ${names[$i]} ($runs runs): over-segmentation $(stats ${over[$i]}) s; p2p-cleaning $(stats ${clean[$i]}) s; sum $(stats ${total[$i]}) s"
  done
  if [ "${CALLGRIND:-0}" = 1 ]; then
    # One run per step, collecting only inside it (--toggle-collect): load-independent counts.
    for i in "${!bins[@]}"; do
      for step in "overSegmentLevels" "prepareCleaning p2pClean"; do
        cg=$(mktemp)
        toggles=()
        for fn in $step; do toggles+=(--toggle-collect="strata::anim::$fn(*)"); done
        valgrind --tool=callgrind --callgrind-out-file="$cg" "${toggles[@]}" \
          "${bins[$i]}" segment --anim "$data/anim/$anim" --threads 1 >/dev/null 2>&1
        echo "$anim ${names[$i]} ${step// / + }: $(sed -n 's/^summary: //p' "$cg") instructions (callgrind, --threads 1)"
        rm -f "$cg"
      done
    done
  fi
  unset over clean total
done
echo "load: $(uptime)"
