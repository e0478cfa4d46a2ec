#!/usr/bin/env bash
# ctest DeployPrometheusScrape: a real Prometheus (Debian's prometheus
# package) on loopback, with a temporary configuration and storage, scrapes a
# real motiond every second and loads deploy/prometheus/alerts.yml. After a
# few requests, its HTTP API must show: the target up, the request series
# (grpc_server_handled_total) and latency series
# (grpc_server_handling_seconds_bucket) with our calls in them, the rule
# groups loaded and evaluating without errors, the recording rules producing
# data and no alert firing.
#   tests/deploy/prometheus_scrape.sh MOTIOND MOTIONCTL MODEL_ROOT DEPLOY_DIR
set -euo pipefail
DEPLOY_TEST=DeployPrometheusScrape
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/lib.sh"
motiond=${1:?usage: prometheus_scrape.sh MOTIOND MOTIONCTL MODEL_ROOT DEPLOY_DIR}
motionctl=${2:?}
models=${3:?}
deploy=${4:?}
need prometheus "Debian package prometheus"
need curl "Debian package curl"
need python3 "Debian package python3"
watchdog 110

start_motiond "$motiond" "$motionctl" "$models"
ctl() { "$motionctl" --addr "$GRPC_ADDR" --deadline 30 "$@"; }

# Prometheus with the repository's rules and a 1 s scrape of this motiond.
cp "$deploy/prometheus/alerts.yml" "$WORK/alerts.yml"
cat >"$WORK/prometheus.yml" <<EOF
global:
  scrape_interval: 1s
  scrape_timeout: 1s
  evaluation_interval: 1s
rule_files: [alerts.yml]
scrape_configs:
  - job_name: motiond
    static_configs:
      - targets: ["$METRICS_ADDR"]
EOF
start_prometheus() {
  local attempt p t0
  for attempt in 1 2 3 4 5; do
    read -r p < <(free_ports 1)
    PROM_LOG="$WORK/prometheus.$attempt.log"
    prometheus --config.file="$WORK/prometheus.yml" --storage.tsdb.path="$WORK/tsdb.$attempt" \
      --web.listen-address="127.0.0.1:$p" --log.level=warn </dev/null >"$PROM_LOG" 2>&1 &
    PROM_PID=$!
    track "$PROM_PID"
    PROM="http://127.0.0.1:$p"
    t0=$SECONDS
    while ((SECONDS - t0 < 60)); do
      if ! kill -0 "$PROM_PID" 2>/dev/null; then
        if grep -q "address already in use" "$PROM_LOG"; then
          say "port $p was taken; retrying"
          continue 2
        fi
        tail_log "$PROM_LOG"
        fail "prometheus exited during startup (log above)"
      fi
      if curl -fsS --max-time 2 "$PROM/-/ready" >/dev/null 2>&1; then
        say "prometheus pid $PROM_PID ready on $PROM after $((SECONDS - t0)) s"
        return 0
      fi
      sleep 0.25
    done
    tail_log "$PROM_LOG"
    fail "prometheus on $PROM was not ready after 60 s"
  done
  fail "could not find a free port for prometheus in 5 attempts"
}
start_prometheus

# Traffic in two rounds with a scrape between them, so the counters and the
# buckets of each method have a sample before they grow (rate() needs that).
# The API checks are in prom_api.py (one process per phase).
python3 "$here/prom_api.py" "$PROM" round1 || { tail_log "$PROM_LOG"; fail "Prometheus does not scrape motiond"; }
ctl generate --weight heavy --balance balanced --seed 1 --count 2 --out "$WORK/gen" --format csv >/dev/null ||
  fail "motionctl generate exited $?"
ctl classify "$WORK"/gen/motion_*.csv >/dev/null || fail "motionctl classify exited $?"
ctl generate --weight feathery --balance balanced --count 1 --out "$WORK/bad" --format json >/dev/null 2>&1 || true
python3 "$here/prom_api.py" "$PROM" scraped1 || fail "the first round of calls did not reach Prometheus"
ctl generate --weight heavy --balance balanced --seed 2 --count 1 --out "$WORK/gen2" --format json >/dev/null ||
  fail "motionctl generate exited $?"
ctl classify "$WORK"/gen/motion_0000.csv >/dev/null || fail "motionctl classify exited $?"
# The model folders of the repository (each with a numbered version) are the models motiond serves.
bundled=$(find "$models" -mindepth 2 -maxdepth 2 -type d -regex '.*/[0-9]+' -printf '%h\n' | sort -u | wc -l)
python3 "$here/prom_api.py" "$PROM" final "$bundled" || { tail_log "$PROM_LOG"; fail "Prometheus API checks (above)"; }
say "passed"
