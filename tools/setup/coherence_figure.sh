#!/usr/bin/env bash
# The temporal-coherence figure of the dynamic trim rules (passes/README.md, "Temporal
# coherence"): each stroke script rendered with --coherence, per-frame CSV, then
# tools/anim/plot_coherence.py -> OUT/coherence.csv + OUT/coherence.svg.
#   bash tools/setup/coherence_figure.sh [OUT] [WxH] [RULE]     (defaults: out/coherence 256x192 confluent)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:-out/coherence}"
size="${2:-256x192}"
rule="${3:-confluent}"
anim="${STRATA_BUILD_DIR:-$root/build}/tools/anim/strata-anim"
strokes="$root/assets/strokes"
horse="$root/../shared/data/anim/horse-gallop.obj"
[ -f "$horse" ] || horse=/work/shared/data/anim/horse-gallop.obj
py=/usr/bin/python3
command -v "$py" > /dev/null || py=python3
mkdir -p "$out"
inputs=()
one() {  # NAME MESH STROKES [render options]
  local name="$1" mesh="$2" s="$3"
  shift 3
  "$anim" render --mesh "$mesh" --strokes "$strokes/$s" --rule "$rule" --size "$size" --coherence \
    --coherence-csv "$out/$name.csv" --out "$out/$name" "$@" | grep -E "coherence|render "
  inputs+=("$name=$out/$name.csv")
}
one sphere_push builtin:sphere sphere_push.json
one sphere_push_clip builtin:sphere sphere_push.json --clip 0,0,0,0,0,1 --cap
one sphere_dents_cross builtin:sphere sphere_dents_cross.json
one torus_fingers_clip "builtin:torus?level=3" torus_fingers.json --clip 0,0,0,0,1,0 --cap
if [ -f "$horse" ]; then
  one horse_push "$horse" horse_push.json
  one horse_legs_fold_clip "$horse" horse_legs_fold.json --clip 0,0,0,1,0,0 --cap
fi
"$py" "$root/tools/anim/plot_coherence.py" "${inputs[@]}" --out "$out"
