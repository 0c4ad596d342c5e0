#!/usr/bin/env bash
# Issue 17's before/after table in one command: vkbench on the default, engine and bunny
# scenes, the `before` build (main at d16e819, in a worktree of its own, built once) and the
# `after` build (this checkout) alternating, REPS repetitions each (default 2), then the
# table of medians: store (every pass but the resolve), resolve, total, resolve / store and
# x ab_fixed per method; f2b's geometry ms per iteration that ran and its skipped
# iterations' cost. The accuracy columns are checked on the first repetition of each build
# (vkbench exits non-zero if a method is wrong). About 8 minutes on an idle 2-core machine.
#   bash tools/setup/bench_perf.sh                 # builds what is missing, then runs
#   REPS=3 SCENES="builtin:default" bash tools/setup/bench_perf.sh
#   METHODS=ab_fixed,kplus_array,kplus_heap BEFORE_DIR=../kplus-base bash tools/setup/bench_perf.sh  # a subset
#   METHODS=zbuffer,f2b BEFORE_DIR=../f2b-before BEFORE_REV=c022c15 bash tools/setup/bench_perf.sh  # f2b only
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
before_rev="${BEFORE_REV:-d16e819}"
before_dir="${BEFORE_DIR:-$(dirname "$root")/perf2-before}"
after_build="${STRATA_BUILD_DIR:-$root/build}"
out="${OUT_DIR:-$root/out/perf}"
reps="${REPS:-2}"
scenes="${SCENES:-builtin:default assets/scenes/engine.json assets/scenes/bunny_cube.json}"
methods="${METHODS:-zbuffer,ab_fixed,ab_linked,ab_prefix,sbuffer,kplus_array,kplus_heap,kb_mdt,f2b}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$root/build/xdg}"
mkdir -p "$XDG_RUNTIME_DIR" "$out"

if [ ! -x "$before_dir/build/tools/vkbench/vkbench" ]; then
  [ -d "$before_dir" ] || git -C "$root" worktree add --detach "$before_dir" "$before_rev"
  STRATA_BUILD_DIR="$before_dir/build" bash "$before_dir/tools/setup/build.sh" >/dev/null
fi
[ -x "$after_build/tools/vkbench/vkbench" ] || bash "$root/tools/setup/build.sh" >/dev/null
echo "load before the run: $(uptime)"
for scene in $scenes; do
  tag_scene=$(basename "${scene#builtin:}" .json)
  # k and slots at the scene's deepest pixel (k+ at k >= max fragments per pixel): from the
  # after build's reference, rounded up to a multiple of 4.
  maxf=$("$after_build/tools/vkbench/vkbench" --scene "$scene" --methods zbuffer --frames 1 --warmup 0 \
           --json "$out/${tag_scene}_probe.json" >/dev/null 2>&1;
         python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['reference']['max_per_pixel'])" \
           "$out/${tag_scene}_probe.json")
  k=$(( (maxf + 3) / 4 * 4 ))
  for r in $(seq "$reps"); do
    for build in before after; do
      bin="$before_dir/build/tools/vkbench/vkbench"
      [ "$build" = after ] && bin="$after_build/tools/vkbench/vkbench"
      acc=(); [ "$r" -gt 1 ] && acc=(--no-accuracy)
      (cd "$root" && "$bin" --scene "$scene" --methods "$methods" --k "$k" --slots "$k" --pool "$k" \
         --max-passes 64 --frames 3 "${acc[@]}" --json "$out/${tag_scene}_${build}_$r.json" >"$out/${tag_scene}_${build}_$r.txt")
    done
  done
  echo "scene $scene: max $maxf fragments per pixel, k = slots = pool = $k"
done
echo "load after the run: $(uptime)"
python3 "$root/tools/setup/bench_perf_table.py" "$out"
