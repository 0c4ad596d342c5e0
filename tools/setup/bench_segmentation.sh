#!/usr/bin/env bash
# Issue 17's segmentation timings: `strata-anim segment` (default options: hierarchical
# clustering, 10 clusters per pose, h = 0.05, 0.1, 0.2) on horse-gallop and samba from
# /work/shared/data (DATA=...), RUNS runs each (default 3); prints the over-segmentation and
# p2p-cleaning wall seconds of every run and their minimum, with the load. Goals (issue 17,
# 2 cores): horse-gallop over-segmentation + cleaning <= 10 ms, samba <= 100 ms.
# CALLGRIND=1 also prints the load-independent instruction counts of the two steps (one
# valgrind --tool=callgrind run per step, --threads 1; minutes).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${STRATA_BUILD_DIR:-$root/build}"
data="${DATA:-/work/shared/data}"
runs="${RUNS:-3}"
[ -x "$build/tools/anim/strata-anim" ] || bash "$root/tools/setup/build.sh" >/dev/null
echo "load: $(uptime)"
for anim in horse-gallop samba; do
  over=(); clean=()
  for r in $(seq "$runs"); do
    log=$("$build/tools/anim/strata-anim" segment --anim "$data/anim/$anim" 2>&1)
    o=$(sed -n 's/^ *over-segmentation: *\([0-9.]*\).*/\1/p' <<<"$log")
    c=$(sed -n 's/^ *p2p-cleaning: *\([0-9.]*\).*/\1/p' <<<"$log")
    over+=("$o"); clean+=("$c")
    echo "$anim run $r: over-segmentation $o s, p2p-cleaning $c s ($(sed -n 's/^ *p2p-cleaning: *[0-9.]* \(.*\)/\1/p' <<<"$log"))"
  done
  mo=$(printf '%s\n' "${over[@]}" | sort -g | head -1); mc=$(printf '%s\n' "${clean[@]}" | sort -g | head -1)
  echo "$anim minimum: over-segmentation $mo s + p2p-cleaning $mc s = $(echo "$mo + $mc" | bc -l) s"
  if [ "${CALLGRIND:-0}" = 1 ]; then
    # One run per step, collecting only inside it (--toggle-collect): load-independent counts.
    for fn in overSegmentLevels p2pClean; do
      cg=$(mktemp)
      valgrind --tool=callgrind --callgrind-out-file="$cg" --toggle-collect="strata::anim::$fn*" \
        "$build/tools/anim/strata-anim" segment --anim "$data/anim/$anim" --threads 1 >/dev/null 2>&1
      echo "$anim $fn: $(sed -n 's/^summary: //p' "$cg") instructions (callgrind, --threads 1)"
      rm -f "$cg"
    done
  fi
done
echo "load: $(uptime)"
