#!/usr/bin/env bash
# The floors of issue 17 (docs/PERFORMANCE.md): two measurement builds whose store / resolve
# shaders do less than the methods need (shaders/CMakeLists.txt STRATA_SHADER_FLOOR; their
# images are wrong, so accuracy is off), run beside the normal build on the default scene:
#   build-floor-a: ab_fixed's store = one atomic per fragment (STORE_ATOMIC), every resolve
#                  reads each fragment once in fetch order, no sort (RESOLVE_READ);
#   build-floor-b: every resolve reads the pixel's count / node indices only (RESOLVE_COUNT);
#   build-floor-c: every resolve fetches the sort keys (one depth word per fragment) but does
#                  not sort them (RESOLVE_KEYS): normal - c is the insertion sort's cost;
#   build-floor-d: the f2b peel pass without shading (PEEL_TEST: the test, the discard, the
#                  late depth test and the output), beside zbuffer, per iteration that ran.
# The normal build adds zbuffer (the geometry floor) and kbuffer (the k+ array without the
# lock) at k 16. REPS repetitions (default 2), interleaved; prints each pass's median.
#   SCENE=assets/scenes/bunny_cube.json K=12 bash tools/setup/bench_floors.sh   # another scene
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
normal="${STRATA_BUILD_DIR:-$root/build}"
out="${OUT_DIR:-$root/out/floors}"
reps="${REPS:-2}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$root/build/xdg}"
mkdir -p "$XDG_RUNTIME_DIR" "$out"
for v in a b c d; do
  dir="$root/build-floor-$v"
  floor="STORE_ATOMIC;RESOLVE_READ"
  [ "$v" = b ] && floor="RESOLVE_COUNT"
  [ "$v" = c ] && floor="RESOLVE_KEYS"
  [ "$v" = d ] && floor="PEEL_TEST"
  # Configured once (as build.sh configures every build); brought up to date with the
  # checkout on every run (only vkbench).
  STRATA_BUILD_DIR="$dir" STRATA_BUILD_TARGET=vkbench bash "$root/tools/setup/build.sh" \
    -DSTRATA_SHADER_FLOOR="$floor" >/dev/null
done
STRATA_BUILD_DIR="$normal" STRATA_BUILD_TARGET=vkbench bash "$root/tools/setup/build.sh" >/dev/null
# SCENE (default builtin:default) and K (default 16: k = slots, at least the scene's deepest pixel).
scene="${SCENE:-builtin:default}"
k="${K:-16}"
methods="zbuffer,ab_fixed,ab_linked,ab_prefix,sbuffer,kplus_array,kplus_heap,kbuffer"
echo "load: $(uptime)"
for r in $(seq "$reps"); do
  for v in normal a b c; do
    bin="$normal/tools/vkbench/vkbench"
    [ "$v" != normal ] && bin="$root/build-floor-$v/tools/vkbench/vkbench"
    (cd "$root" && "$bin" --scene "$scene" --methods "$methods" --k "$k" --slots "$k" --frames 3 --no-accuracy \
       --json "$out/floor_${v}_$r.json" >/dev/null)
  done
done
# The f2b floor: zbuffer and f2b, normal and floor-d, interleaved.
for r in $(seq "$reps"); do
  for v in normal d; do
    bin="$normal/tools/vkbench/vkbench"
    [ "$v" = d ] && bin="$root/build-floor-d/tools/vkbench/vkbench"
    (cd "$root" && "$bin" --scene "$scene" --methods zbuffer,f2b --pool "$k" --max-passes 64 --frames 3 --no-accuracy \
       --json "$out/f2b_${v}_$r.json" >/dev/null)
  done
done
echo "load: $(uptime)"
python3 - "$out" "$reps" "$root/tools/setup" <<'PY'
import json, statistics, sys
out, reps = sys.argv[1], int(sys.argv[2])
sys.path.insert(0, sys.argv[3])
from bench_perf_table import method_rows  # the f2b geometry pass per iteration that ran, as bench_perf.sh counts it
rows = {}
for v in ("normal", "d"):
    for r in range(1, reps + 1):
        m = method_rows(json.load(open(f"{out}/f2b_{v}_{r}.json")))
        rows.setdefault(v, []).append((m["zbuffer"]["total"], m["f2b"]["per_iteration"]))
print("| f2b build | zbuffer ms | f2b geometry ms per iteration that ran | x zbuffer |")
print("|---|---|---|---|")
for v, vals in rows.items():
    name = "normal" if v == "normal" else "floor-d (no shading)"
    for stat, pick in ((f"median of {reps}", statistics.median), (f"least of {reps}", min)):
        z, per = pick(x[0] for x in vals), pick(x[1] for x in vals)
        print(f"| {name} ({stat}) | {z:.1f} | {per:.1f} | {per / z:.2f} |")
PY
python3 - "$out" "$reps" <<'PY'
import json, statistics, sys
out, reps = sys.argv[1], int(sys.argv[2])
table = {}
for v in ("normal", "a", "b", "c"):
    for r in range(1, reps + 1):
        for m in json.load(open(f"{out}/floor_{v}_{r}.json"))["methods"]:
            for p in m["passes"]:
                if p["pass"].endswith((".store", ".resolve_oit", ".zbuffer", ".depth")) or m["method"] == "zbuffer":
                    table.setdefault((m["method"], p["pass"]), {}).setdefault(v, []).append(p["gpu_ms"]["median"])
print("| method | pass | normal ms | floor-a ms (store: 1 atomic; resolve: read once, no sort) | floor-b ms (resolve: count only) | floor-c ms (resolve: keys fetched, not sorted) |")
print("|---|---|---|---|---|---|")
for (m, p), vals in table.items():
    cell = lambda v: f"{statistics.median(vals[v]):.1f}" if v in vals else "-"
    print(f"| {m} | {p} | {cell('normal')} | {cell('a')} | {cell('b')} | {cell('c')} |")
PY
