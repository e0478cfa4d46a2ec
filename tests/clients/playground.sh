#!/usr/bin/env bash
# The browser playground (clients/playground) in headless Chromium against a
# live motiond that serves it (--http-listen) on a copy of the bundled models.
#   tests/clients/playground.sh MOTIOND MOTIONCTL MOTION_LAB
# motiond serves the playground built into it: when its page or script differ
# from clients/playground's (edited since the build) the test fails, unless
# MOTION_PLAYGROUND_FROM_SOURCE=1 has the browser take them from
# clients/playground instead (three.js and the API still from motiond).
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
start_motiond "$motiond" "$motionctl" "$WORK/models" --http
http_port=$HTTP_PORT
curl -sf "http://127.0.0.1:$http_port/" | grep -q "motion playground" ||
  fail "motiond does not serve the playground at / (was it built without clients/playground/node_modules?)"
stale=()
for asset in /=index.html /static/playground.js=playground.js /static/vicon_csv.js=vicon_csv.js; do
  curl -sf "http://127.0.0.1:$http_port${asset%%=*}" | cmp -s - "$repo_root/clients/playground/${asset#*=}" ||
    stale+=("${asset#*=}")
done
source_dir=""
if ((${#stale[@]})); then
  [[ ${MOTION_PLAYGROUND_FROM_SOURCE:-} == 1 ]] ||
    fail "motiond serves another ${stale[*]} than clients/playground's (rebuild it, or MOTION_PLAYGROUND_FROM_SOURCE=1)"
  say "motiond's ${stale[*]} differ from clients/playground's: the browser takes them from clients/playground"
  source_dir="$repo_root/clients/playground"
fi
"$lab" synth --out "$WORK/corpus" --participants 1 --seed 4242 >/dev/null
trial=$(awk -F, 'NR > 1 && $4 == "heavy" {print $NF; exit}' "$WORK/corpus/manifest.csv")
trial_c3d="$WORK/$(basename "${trial%.*}").c3d"
"$lab" convert "$WORK/corpus/$trial" "$trial_c3d" --c3d-integer >/dev/null
cd "$repo_root/clients/playground"
MOTION_PLAYGROUND_DIR="$source_dir" MOTION_HTTP="http://127.0.0.1:$http_port" MOTION_TRIAL="$WORK/corpus/$trial" MOTION_TRIAL_C3D="$trial_c3d" \
  node --test tests/playground.test.mjs
