#!/usr/bin/env bash
# Issue 13's closing measurement of the automatic method choice, with low noise: for every
# built-in scene and three scene files the tests do not use (soup, glasshouse, atrium), one
# `vkbench --regret ROUNDS` run: auto's choice and every candidate that meets the requirement
# (with the parameters that make it meet it), each checked once against the exact reference,
# then all timed interleaved (round robin, the order rotated every round, after a warm-up
# round), median of ROUNDS, regret = auto / the fastest meeting it with a 95 % bootstrap
# interval, and a verdict against the goal 1.15 (meets / within noise / misses). Ends with the
# table. The cost model is calibrated first when this device has none cached.
# Usage: regret.sh [OUTDIR] [WxH] [REQ] [ROUNDS]     (default out/regret 256x192 exact 9)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
vk="${VKBENCH:-$root/build/tools/vkbench/vkbench}"
out="${1:-out/regret}"; size="${2:-256x192}"; req="${3:-exact}"; rounds="${4:-9}"
mkdir -p "$out"
scenes=(builtin:default builtin:quads builtin:cubes builtin:synthetic builtin:peelstack builtin:coplanar
        builtin:threecubes builtin:selfcross builtin:csgpair builtin:cubeminus builtin:thinplate builtin:nurbs
        "$root/assets/scenes/soup.json" "$root/assets/scenes/glasshouse.json" "$root/assets/scenes/atrium.json")
start=$(date +%s)
echo "regret.sh: $size, $req, $rounds rounds; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
fail=0
for s in "${scenes[@]}"; do
  name="$(basename "${s#builtin:}" .json)"; name="${name%%\?*}"
  t0=$(date +%s)
  if ! "$vk" --scene "$s" --size "$size" --warmup 1 --regret "$rounds" --accuracy "$req" \
       --json "$out/$name.json" > "$out/$name.txt" 2>&1; then
    fail=1
  fi
  echo "$name ($(( $(date +%s) - t0 )) s): $(grep -E '^regret: ' "$out/$name.txt" || tail -1 "$out/$name.txt")"
done
python3 - "$out" "${scenes[@]}" <<'PY'
import json, os, sys
out = sys.argv[1]
print()
print("| scene | auto's choice | fastest meeting it | regret [95 %] | goal 1.15 | auto met |")
print("|---|---|---|---|---|---|")
for s in sys.argv[2:]:
    name = os.path.basename(s.replace("builtin:", "")).split("?")[0].removesuffix(".json")
    try:
        r = json.load(open(os.path.join(out, name + ".json")))["regret"]
    except Exception as e:
        print(f"| {name} | (no result: {e}) | | | | |")
        continue
    g = r.get("regret")
    if not g:
        print(f"| {name} | {r['chosen']} | none other meets | - | - | {'yes' if r['met'] else 'NO'} |")
        continue
    print(f"| {name} | {r['chosen']} {g['auto_ms']:.2f} ms | {g['fastest']} {g['fastest_ms']:.2f} ms | "
          f"{g['value']:.2f} [{g['ci95'][0]:.2f}..{g['ci95'][1]:.2f}] | {g['verdict']} | {'yes' if r['met'] else 'NO'} |")
PY
echo "regret.sh: $(( $(date +%s) - start )) s, load $(cut -d' ' -f1-3 /proc/loadavg)"
exit $fail
