#!/usr/bin/env bash
# The Blender add-on (clients/blender) headless in Debian's blender: its operator generates two
# carries from a live motiond through motion_client (installed as a user would, into a venv on
# Debian's python3-grpcio, -protobuf and -numpy) and imports them as animated armatures, then two
# of the served default version with a destination and the bowl's size (version 10, label "previous",
# takes neither).
#   tests/clients/blender_addon.sh MOTIOND MOTIONCTL
set -euo pipefail
motiond=$1 motionctl=$2
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
DEPLOY_TEST=blender-addon
source "$repo_root/tests/deploy/lib.sh"
watchdog 300
need blender "the add-on is tested in Debian's blender"
/usr/bin/python3 -m venv --system-site-packages "$WORK/venv"
mkdir -p "$WORK/src/clients" && cp -a "$repo_root/clients/python" "$WORK/src/clients/" && cp -a "$repo_root/proto" "$WORK/src/"
"$WORK/venv/bin/pip" install --quiet --no-build-isolation --no-index "$WORK/src/clients/python"
site=$("$WORK/venv/bin/python" -c 'import motion_client, os; print(os.path.dirname(os.path.dirname(motion_client.__file__)))')
cp -a "$repo_root/models" "$WORK/models"
start_motiond "$motiond" "$motionctl" "$WORK/models"
HOME=$WORK PYTHONPATH=$site timeout 240 blender -b --factory-startup --python-exit-code 1 \
  --python "$repo_root/clients/blender/tests/addon_check.py" -- "$repo_root/clients/blender" "$GRPC_ADDR" \
  >"$WORK/blender.log" 2>&1 || { cat "$WORK/blender.log" >&2; fail "the add-on check failed (log above)"; }
grep -E "^blender" "$WORK/blender.log"
