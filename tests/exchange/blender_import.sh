#!/usr/bin/env bash
# ctest BlenderImport: a simulated trial exported by `motion-lab convert` as
# BVH and glTF binary opens in Blender (Debian's blender, headless) with the
# rig's joint hierarchy, frame count and frame time, and the head, hands and
# toes within 2 cm of the skeleton solver's (blender_import_check.py). Fails,
# never skips, when blender is missing: scripts/install-deps.sh installs it.
#   tests/exchange/blender_import.sh MOTION_LAB MOTION_EXPORT_FIXTURE
set -euo pipefail
lab=${1:?usage: blender_import.sh MOTION_LAB MOTION_EXPORT_FIXTURE}
fixture=${2:?usage: blender_import.sh MOTION_LAB MOTION_EXPORT_FIXTURE}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
command -v blender >/dev/null || {
  echo "FAIL: blender is not installed (Debian package blender; scripts/install-deps.sh installs it)" >&2
  exit 1
}
dir=$(mktemp -d "${TMPDIR:-/tmp}/motion-blender-import.XXXXXX")
trap 'rm -rf "$dir"' EXIT
"$fixture" "$dir"
"$lab" convert "$dir/trial.json" "$dir/trial.bvh"
"$lab" convert "$dir/trial.json" "$dir/trial.glb"
# Blender's own home and caches stay in the temporary folder.
HOME=$dir timeout 120 blender -b --factory-startup --python-exit-code 1 \
  --python "$here/blender_import_check.py" -- "$dir/expected.json" "$dir/trial.bvh" "$dir/trial.glb" \
  >"$dir/blender.log" 2>&1 || {
  cat "$dir/blender.log" >&2
  echo "FAIL: the Blender import check failed (log above)" >&2
  exit 1
}
grep -E "^blender (BVH|glb):" "$dir/blender.log"
