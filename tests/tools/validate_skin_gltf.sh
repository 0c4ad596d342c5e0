#!/usr/bin/env bash
# glTF export of strata-anim skin checked by the Khronos glTF validator (npm package
# gltf-validator, installed by tools/setup/deps.sh into third_party/npm): rigid rest-pose
# LBS (.glb), affine p2p LBS (.gltf, rigid approximation + matrices in extras) and DQS.
# Every file must have 0 errors and 0 warnings. Exit 77 (ctest: skipped) without node or
# the validator.  Usage: validate_skin_gltf.sh STRATA_ANIM ANIM_DIR OUT_DIR SOURCE_DIR
set -euo pipefail
anim="$1" data="$2" out="$3" src="$4"
modules="$src/third_party/npm/node_modules"
command -v node >/dev/null || { echo "node not installed: skipped"; exit 77; }
[ -f "$modules/gltf-validator/package.json" ] || { echo "gltf-validator not installed ($modules): skipped"; exit 77; }
mkdir -p "$out"
fail=0
run() {
  local file="$1"; shift
  "$anim" skin --anim "$data" --poses 8 --bones 10 --max-iterations 3 "$@" --out "$out/$file" >"$out/$file.log" 2>&1 ||
    { cat "$out/$file.log"; exit 1; }
  node "$src/tools/anim/validate_gltf.js" "$out/$file" "$modules" || fail=1
}
run rigid.glb --method rest --model lbs
run affine_p2p.gltf --method p2p --model lbs --transforms affine --corrections weights,vertex
run dqs.glb --method rest --model dqs
exit $fail
