#!/usr/bin/env bash
# Issue 13's closing measurement: for each scene, vkbench's auto against every candidate it
# chooses from (each with the parameters that make it exact on that scene: slots = k = max
# fragments per pixel, pool = ceil(F / pixels)) in one run; prints the regret line and
# whether auto met the requirement. Usage: auto_regret.sh OUTDIR [WxH] [REQ] [SCENE ...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
vk="${VKBENCH:-$root/build/tools/vkbench/vkbench}"
out="$1"; size="${2:-384x288}"; req="${3:-exact}"; shift $(( $# < 3 ? $# : 3 ))
mkdir -p "$out"
scenes=("$@")
if [ ${#scenes[@]} -eq 0 ]; then
  scenes=(builtin:default builtin:quads builtin:cubes builtin:synthetic builtin:peelstack builtin:coplanar
          builtin:threecubes builtin:selfcross builtin:csgpair builtin:cubeminus builtin:thinplate builtin:nurbs
          assets/scenes/soup.json assets/scenes/glasshouse.json assets/scenes/atrium.json)
fi
methods=ab_fixed,ab_linked,ab_prefix,sbuffer,kplus_array,kplus_heap,kplus_sb
for s in "${scenes[@]}"; do
  name="$(basename "${s#builtin:}" .json)"; name="${name%%\?*}"
  "$vk" --scene "$s" --size "$size" --frames 1 --warmup 0 --methods auto --accuracy "$req" --no-accuracy \
        --json "$out/${name}_stats.json" >/dev/null
  read -r maxf frags < <(python3 -c "import json,sys;a=json.load(open(sys.argv[1]))['methods'][0]['auto']['stats'];print(a['max_per_pixel'],a['fragments'])" "$out/${name}_stats.json")
  w="${size%x*}"; h="${size#*x}"
  pool=$(( (frags + w * h - 1) / (w * h) )); [ "$pool" -lt 1 ] && pool=1
  k=$maxf; [ "$k" -lt 1 ] && k=1
  "$vk" --scene "$s" --size "$size" --frames 3 --methods "auto,$methods" --accuracy "$req" \
        --slots "$k" --k "$k" --pool "$pool" --max-resolve $(( k > 256 ? k : 256 )) \
        --json "$out/${name}.json" > "$out/${name}.txt" 2>&1 || true
  echo "$name (max $maxf, F $frags): $(grep -E '^auto -> ' "$out/${name}.txt" | head -1 | cut -d: -f1) | $(grep -E '^auto: ' "$out/${name}.txt" || echo 'no regret line')"
done
