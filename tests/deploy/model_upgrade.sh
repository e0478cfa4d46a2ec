#!/usr/bin/env bash
# ctest DeployModelUpgrade: the model upgrade procedure of docs/operations.md
# on a real motiond serving a copy of the bundled repository:
#   a new version directory + SIGHUP          -> served, motion_model_info follows;
#   a broken newest version + motionctl reload -> exit 5, the old version keeps serving, SERVING;
#   ReloadModels without the bearer token      -> exit 6;
#   rollback (remove the newer versions) + reload -> the old version again.
#   tests/deploy/model_upgrade.sh MOTIOND MOTIONCTL MODEL_ROOT
set -euo pipefail
DEPLOY_TEST=DeployModelUpgrade
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
motiond=${1:?usage: model_upgrade.sh MOTIOND MOTIONCTL MODEL_ROOT}
motionctl=${2:?}
models=${3:?}
need curl "Debian package curl"
watchdog 110

repo=$WORK/models
mkdir -p "$repo"
cp -a "$models/classifier-balance" "$models/generator-cond" "$repo/"
rm -f "$repo/classifier-balance/versions.json"  # this copy's policy: the newest version serves
v1=$(find "$repo/classifier-balance" -mindepth 1 -maxdepth 1 -type d -regex '.*/[0-9]+' -printf '%f\n' | sort -n | tail -n1)
[[ -n $v1 ]] || fail "no version of classifier-balance in $models"
echo "deploy-test-token" >"$WORK/token"
start_motiond "$motiond" "$motionctl" "$repo" --auth-token-file "$WORK/token"
ctl() { "$motionctl" --addr "$GRPC_ADDR" --deadline 30 "$@"; }
served() { ctl models | awk '$1 == "classifier-balance" {print $3}'; }
info() { curl -fsS --max-time 5 "http://$METRICS_ADDR/metrics" | grep -o 'motion_model_info{model="classifier-balance",version="[0-9]*"} 1' || true; }
[[ $(served) == "v$v1" ]] || fail "serves $(served), expected v$v1"

# 1. Publish a new version (staged beside, then renamed in) and SIGHUP.
v2=$((v1 + 1))
cp -a "$repo/classifier-balance/$v1" "$WORK/staged"
mv "$WORK/staged" "$repo/classifier-balance/$v2"
kill -HUP "$MOTIOND_PID"
for ((i = 0; i < 100; i++)); do
  [[ $(served) == "v$v2" ]] && break
  sleep 0.1
done
[[ $(served) == "v$v2" ]] || fail "after SIGHUP still serving $(served), not v$v2"
[[ $(info) == *"version=\"$v2\""* ]] || fail "motion_model_info does not show version $v2: $(info)"
say "ok: new version $v2 served after SIGHUP"

# 2. A broken newest version: reload reports it, the previous version keeps serving.
v3=$((v2 + 1))
mkdir "$repo/classifier-balance/$v3"
head -c 1000 "$repo/classifier-balance/$v2/model.ckpt" >"$repo/classifier-balance/$v3/model.ckpt"
rc=0
ctl reload >/dev/null 2>&1 || rc=$?
((rc == 6)) || fail "reload without the token exited $rc, not 6 (unauthenticated)"
rc=0
out=$(ctl --token-file "$WORK/token" reload 2>&1) || rc=$?
((rc == 5)) || fail "reload with a broken version exited $rc, not 5 (failed precondition): $out"
grep -q "FAILED" <<<"$out" || fail "reload did not report the broken version: $out"
[[ $(served) == "v$v2" ]] || fail "a broken version $v3 replaced v$v2: now $(served)"
[[ $(ctl health) == SERVING ]] || fail "not SERVING with a broken newest version"
ctl models | grep -q "version $v3 failed to load" || fail "motionctl models does not show the load error"
say "ok: broken version $v3 rejected, v$v2 still served"

# 3. Roll back: remove the newer versions and reload.
rm -rf "${repo:?}/classifier-balance/$v3" "${repo:?}/classifier-balance/$v2"
ctl --token-file "$WORK/token" reload >/dev/null || fail "reload after the rollback exited $?"
[[ $(served) == "v$v1" ]] || fail "after the rollback serving $(served), not v$v1"
[[ $(info) == *"version=\"$v1\""* ]] || fail "motion_model_info does not show version $v1 after the rollback: $(info)"
say "ok: rolled back to v$v1"
say "passed"
