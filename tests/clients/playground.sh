#!/usr/bin/env bash
# The browser playground (clients/playground) in headless Chromium against a
# live motiond that serves it (--http-listen) on a copy of the bundled models.
#   tests/clients/playground.sh MOTIOND MOTIONCTL MOTION_LAB
set -euo pipefail
motiond=$1 motionctl=$2 lab=$3
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
DEPLOY_TEST=playground
source "$repo_root/tests/deploy/lib.sh"
watchdog 240
need node "the playground's test runs on Node.js"
need chromium "the playground is tested in Debian's chromium"
[[ -d $repo_root/clients/playground/node_modules/playwright-core ]] ||
  fail "clients/playground/node_modules is missing (scripts/install-deps.sh runs npm ci there)"
cp -a "$repo_root/models" "$WORK/models"
read -r http_port < <(free_ports 1)
start_motiond "$motiond" "$motionctl" "$WORK/models" --http-listen "127.0.0.1:$http_port"
curl -sf "http://127.0.0.1:$http_port/" | grep -q "motion playground" ||
  fail "motiond does not serve the playground at / (was it built without clients/playground/node_modules?)"
"$lab" synth --out "$WORK/corpus" --participants 1 --seed 4242 >/dev/null
trial=$(awk -F, 'NR > 1 && $4 == "heavy" {print $NF; exit}' "$WORK/corpus/manifest.csv")
trial_c3d="$WORK/$(basename "${trial%.*}").c3d"
"$lab" convert "$WORK/corpus/$trial" "$trial_c3d" --c3d-integer >/dev/null
cd "$repo_root/clients/playground"
MOTION_HTTP="http://127.0.0.1:$http_port" MOTION_TRIAL="$WORK/corpus/$trial" MOTION_TRIAL_C3D="$trial_c3d" \
  node --test tests/playground.test.mjs
