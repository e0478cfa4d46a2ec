#!/usr/bin/env bash
# ctest DeployMotiondMetrics: a real motiond on loopback with the bundled
# model repository, driven by motionctl as an operator would:
#   motionctl --help; health (server and motion.v1.MotionService); models;
#   generate (JSON and CSV); classify the generated CSV; an invalid request;
#   SIGHUP (hot reload) keeps it SERVING;
#   curl /metrics | promtool check metrics, the series the alerts and the
#   dashboard use exist (metric_names_check.py);
#   SIGTERM drains and exits 0.
#   tests/deploy/motiond_metrics.sh MOTIOND MOTIONCTL MODEL_ROOT DEPLOY_DIR
set -euo pipefail
DEPLOY_TEST=DeployMotiondMetrics
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/lib.sh"
motiond=${1:?usage: motiond_metrics.sh MOTIOND MOTIONCTL MODEL_ROOT DEPLOY_DIR}
motionctl=${2:?}
models=${3:?}
deploy=${4:?}
need promtool "Debian package prometheus"
need curl "Debian package curl"
need python3 "Debian package python3"
watchdog 110

# The CLI documents every command an operator needs.
help=$("$motionctl" --help) || fail "motionctl --help exited $?"
for cmd in classify generate train models reload health bench; do
  grep -qw "$cmd" <<<"$help" || fail "motionctl --help does not list '$cmd'"
done
"$motiond" --help >/dev/null || fail "motiond --help exited $?"

start_motiond "$motiond" "$motionctl" "$models"
ctl() { "$motionctl" --addr "$GRPC_ADDR" --deadline 30 "$@"; }

[[ $(ctl health --service motion.v1.MotionService) == SERVING ]] ||
  fail "health of motion.v1.MotionService (the readiness probe's service) is not SERVING"
rc=0
ctl health --service no.such.Service >/dev/null 2>&1 || rc=$?
((rc != 0)) || fail "health of an unknown service answered SERVING"

listing=$(ctl models) || fail "motionctl models exited $?"
for m in classifier-weight classifier-balance classifier-strategy generator-cond; do
  grep -q "^$m " <<<"$listing" || fail "motionctl models does not list $m: $listing"
done

ctl generate --weight heavy --balance balanced --seed 42 --count 2 --out "$WORK/json" --format json >/dev/null ||
  fail "motionctl generate --format json exited $?"
files=("$WORK"/json/motion_*.json)
((${#files[@]} == 2)) || fail "generate --count 2 wrote ${#files[@]} files"
python3 - "${files[0]}" <<'PY' || fail "generated JSON is not a motion"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["frames"] > 0 and len(m["marker_names"]) == 16, m.keys()
assert len(m["positions"]) == m["frames"] * 16 * 3
assert m["seed"] == 42 and m["model"] == "generator-cond", (m["seed"], m["model"])
PY
ctl generate --weight heaviest --balance unbalanced --seed 7 --count 3 --out "$WORK/csv" --format csv >/dev/null ||
  fail "motionctl generate --format csv exited $?"
classified=$(ctl classify --json "$WORK"/csv/motion_*.csv) || fail "motionctl classify exited $?"
(($(grep -c '"weight"' <<<"$classified") == 3)) || fail "classify --json of 3 files: $classified"
rc=0
ctl generate --weight feathery --balance balanced --count 1 --out "$WORK/bad" --format json >/dev/null 2>&1 || rc=$?
((rc == 4)) || fail "generate with an unknown weight exited $rc, not 4 (invalid argument)"

# Hot reload: SIGHUP rescans the model root and keeps serving.
kill -HUP "$MOTIOND_PID"
for ((i = 0; i < 100; i++)); do
  grep -q "SIGHUP: reloading models" "$MOTIOND_LOG" && break
  sleep 0.1
done
grep -q "SIGHUP: reloading models" "$MOTIOND_LOG" || fail "no reload logged after SIGHUP"
[[ $(ctl health) == SERVING ]] || fail "not SERVING after SIGHUP"

# The scrape: valid exposition format, lint-clean, with the series we alert on.
curl -fsS --max-time 10 "http://$METRICS_ADDR/metrics" -o "$WORK/metrics.txt" ||
  fail "curl http://$METRICS_ADDR/metrics failed"
lint=$(promtool check metrics <"$WORK/metrics.txt" 2>&1) || {
  echo "$lint" >&2
  fail "promtool check metrics found problems in motiond's /metrics (above)"
}
expect() {
  grep -qE "$1" "$WORK/metrics.txt" || fail "/metrics has no line matching '$1'"
}
expect '^grpc_server_started_total\{.*grpc_method="Generate"'
expect '^grpc_server_handled_total\{grpc_code="OK",grpc_method="Generate",grpc_service="motion.v1.MotionService",grpc_type="unary"\} 2$'
expect '^grpc_server_handled_total\{grpc_code="OK",grpc_method="Classify".*\} 3$'
expect '^grpc_server_handled_total\{grpc_code="InvalidArgument",grpc_method="Generate"'
expect '^grpc_server_handling_seconds_bucket\{grpc_method="Classify".*le="\+Inf"\} 3$'
expect '^motion_generated_sequences_total 5$'
expect '^motion_classified_sequences_total 3$'
expect '^motion_model_info\{model="classifier-weight",version="[0-9]+"\} 1$'
expect '^motion_model_info\{model="generator-cond",version="[0-9]+"\} 1$'
expect '^motion_requests_in_flight 0$'
expect '^motion_train_progress_ratio 0$'
expect '^motion_train_jobs_total\{result="failed"\} 0$'
python3 "$here/metric_names_check.py" "$WORK/metrics.txt" "$deploy/prometheus/alerts.yml" \
  "$deploy/grafana/dashboards/motion.json" || fail "alerts.yml or the dashboard use metrics motiond does not serve"

# Graceful stop: SIGTERM drains, NOT_SERVING, exit 0.
t0=$SECONDS
kill -TERM "$MOTIOND_PID"
rc=0
wait "$MOTIOND_PID" || rc=$?
((rc == 0)) || { tail_log "$MOTIOND_LOG"; fail "motiond exited $rc on SIGTERM, not 0"; }
grep -q "motiond stopped" "$MOTIOND_LOG" || fail "motiond did not log its graceful stop"
say "SIGTERM -> exit 0 in $((SECONDS - t0)) s"
say "passed"
