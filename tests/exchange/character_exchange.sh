#!/usr/bin/env bash
# ctest CharacterExchange: a simulated trial and two motions of the bundled
# generator as character animations (`motion-lab convert --fps 60 --height
# 1.80`, BVH and glb), every glb through the Khronos glTF validator with 0
# errors (tests/gltf_validator/validate_glb.js; `npm ci` there installs it),
# and all of them imported by Blender headless (character_import_check.py).
# Fails, never skips, when blender, node or the validator is missing.
#   tests/exchange/character_exchange.sh MOTION_LAB MOTION_CHARACTER_FIXTURE [GENERATOR]
set -euo pipefail
lab=${1:?usage: character_exchange.sh MOTION_LAB MOTION_CHARACTER_FIXTURE [GENERATOR]}
fixture=${2:?usage: character_exchange.sh MOTION_LAB MOTION_CHARACTER_FIXTURE [GENERATOR]}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
validator=$here/../gltf_validator
command -v blender >/dev/null || { echo "FAIL: blender is not installed (Debian package blender)" >&2; exit 1; }
command -v node >/dev/null || { echo "FAIL: node is not installed (Debian package nodejs)" >&2; exit 1; }
[[ -d $validator/node_modules/gltf-validator ]] || {
  echo "FAIL: the glTF validator is not installed: (cd tests/gltf_validator && npm ci)" >&2
  exit 1
}
dir=$(mktemp -d "${TMPDIR:-/tmp}/motion-character-exchange.XXXXXX")
trap 'rm -rf "$dir"' EXIT
"$fixture" "$dir" 1.80 60 ${3:+"$3"}
cases=(trial)
[[ -n ${3:-} ]] && cases+=(generated_0 generated_1)
args=()
for name in "${cases[@]}"; do
  for ext in bvh glb; do
    "$lab" convert "$dir/$name.json" "$dir/$name.$ext" --fps 60 --height 1.80 >/dev/null
  done
  args+=("$dir/$name.expected.json" "$dir/$name.bvh" "$dir/$name.glb")
done
node "$validator/validate_glb.js" "$dir"/*.glb | sed "s|$dir/||"
HOME=$dir timeout 180 blender -b --factory-startup --python-exit-code 1 \
  --python "$here/character_import_check.py" -- "${args[@]}" >"$dir/blender.log" 2>&1 || {
  cat "$dir/blender.log" >&2
  echo "FAIL: the Blender import check of the character animations failed (log above)" >&2
  exit 1
}
grep -E "^blender" "$dir/blender.log"
