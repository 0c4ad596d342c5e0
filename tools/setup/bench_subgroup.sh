#!/usr/bin/env bash
# The subgroup-cooperative resolve (measurement variant, shaders/include/resolve_subgroup.glsl)
# against the per-pixel resolve, interleaved in one run (docs/PERFORMANCE.md "Subgroup-
# cooperative resolve"). Builds vkbench with -DSTRATA_RESOLVE_SUBGROUP=ON in $SG_DIR (brought
# up to date on every run); the per-pixel build is $BUILD (the normal build). Prints the load, then per method
# the resolve_oit and store medians of REPS runs of each build, alternating.
#   SCENE (builtin:default), K (16), REPS (5), METHODS (ab_fixed,ab_linked: ab_linked does not
#   take the variant, so it is the run's noise control)
#   CALLGRIND=1: also the instruction counts of the two JIT shaders (store, resolve) of
#   ab_fixed at 512x384, one frame, each build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${BUILD:-$root/build}"
SG_DIR="${SG_DIR:-$root/build-sg}"
SCENE="${SCENE:-builtin:default}"
K="${K:-16}"
REPS="${REPS:-5}"
METHODS="${METHODS:-ab_fixed,ab_linked}"
out="${OUT:-$root/out/subgroup}"
mkdir -p "$out"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/xdg-$(id -u)}"
mkdir -p "$XDG_RUNTIME_DIR"
# Both builds brought up to date with the checkout on every run (only vkbench).
STRATA_BUILD_DIR="$SG_DIR" STRATA_BUILD_TARGET=vkbench bash "$root/tools/setup/build.sh" -DSTRATA_RESOLVE_SUBGROUP=ON >/dev/null
STRATA_BUILD_DIR="$BUILD" STRATA_BUILD_TARGET=vkbench bash "$root/tools/setup/build.sh" >/dev/null
echo "load before: $(uptime)"
for r in $(seq 1 "$REPS"); do
  for b in per_pixel subgroup; do
    dir="$BUILD"
    [ "$b" = subgroup ] && dir="$SG_DIR"
    (cd "$root" && "$dir/tools/vkbench/vkbench" --scene "$SCENE" --methods "$METHODS" --k "$K" --slots "$K" --pool "$K" \
      --frames 3 --no-accuracy --json "$out/$b-$r.json" >/dev/null)
  done
done
echo "load after:  $(uptime)"
python3 - "$out" "$REPS" "$METHODS" <<'EOF'
import json, statistics, sys
out, reps, methods = sys.argv[1], int(sys.argv[2]), sys.argv[3].split(',')
for method in methods:
    for b in ('per_pixel', 'subgroup'):
        res, sto = [], []
        for r in range(1, reps + 1):
            j = json.load(open(f'{out}/{b}-{r}.json'))
            m = [x for x in j['methods'] if x['method'] == method][0]
            for p in m['passes']:
                if p['pass'].endswith('.resolve_oit'): res.append(p['gpu_ms']['median'])
                if p['pass'].endswith('.store'): sto.append(p['gpu_ms']['median'])
        print(f"{method:10s} {b:9s} resolve_oit median {statistics.median(res):7.1f} ms "
              f"(runs {' '.join(f'{x:.1f}' for x in res)})  store median {statistics.median(sto):6.1f} ms")
EOF
if [ "${CALLGRIND:-0}" = 1 ]; then
  for b in per_pixel subgroup; do
    dir="$BUILD"
    [ "$b" = subgroup ] && dir="$SG_DIR"
    (cd "$root" && LP_NUM_THREADS=0 valgrind --tool=callgrind --callgrind-out-file="$out/cg-$b.out" \
      "$dir/tools/vkbench/vkbench" --scene "$SCENE" --methods ab_fixed --k "$K" --slots "$K" --size 512x384 \
      --frames 1 --warmup 0 --no-accuracy >/dev/null 2>&1)
    echo "$b: JIT shaders (instructions): $(callgrind_annotate "$out/cg-$b.out" | grep '???:0x' | head -2 | awk '{print $1}' | tr '\n' ' ')"
  done
fi
