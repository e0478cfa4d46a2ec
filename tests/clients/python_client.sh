#!/usr/bin/env bash
# clients/python as a user installs it (pip into a venv that sees Debian's python3-grpcio,
# -protobuf and -numpy, no index), then its tests against a live motiond on a copy of the
# bundled models with a bearer token.
#   tests/clients/python_client.sh MOTIOND MOTIONCTL MOTION_LAB
set -euo pipefail
motiond=$1 motionctl=$2 lab=$3
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
DEPLOY_TEST=python-client
source "$repo_root/tests/deploy/lib.sh"
watchdog 300
python=/usr/bin/python3
"$python" -m venv --system-site-packages "$WORK/venv"
# The package builds in place (its stubs are generated beside its sources): a copy keeps the checkout clean.
mkdir -p "$WORK/src/clients" && cp -a "$repo_root/clients/python" "$WORK/src/clients/" && cp -a "$repo_root/proto" "$WORK/src/"
"$WORK/venv/bin/pip" install --quiet --no-build-isolation --no-index "$WORK/src/clients/python"
say "installed: $("$WORK/venv/bin/pip" show motion-client | sed -n 's/^Version: //p')"
cp -a "$repo_root/models" "$WORK/models"
echo "python-client-token" >"$WORK/token"
start_motiond "$motiond" "$motionctl" "$WORK/models" --auth-token-file "$WORK/token"
"$lab" synth --out "$WORK/corpus" --participants 1 --seed 4242 >/dev/null
trial=$(awk -F, 'NR > 1 && $4 == "heavy" {print $NF; exit}' "$WORK/corpus/manifest.csv")
trial_c3d="$WORK/$(basename "${trial%.*}").c3d"
"$lab" convert "$WORK/corpus/$trial" "$trial_c3d" >/dev/null
cd "$WORK"
MOTION_ADDR=$GRPC_ADDR MOTION_TOKEN=python-client-token MOTION_TRIAL="$WORK/corpus/$trial" MOTION_TRIAL_C3D="$trial_c3d" \
  "$WORK/venv/bin/python" -m unittest discover -v -s "$repo_root/clients/python/tests"
