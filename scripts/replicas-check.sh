#!/usr/bin/env bash
# Two motiond replicas behind one address, run and checked: a podman pod holds HAProxy (the
# balancer image, deploy/haproxy) and two server containers (read-only root, uid 10001) that share
# one mounted model repository; only the balancer's gRPC and statistics ports are published (on
# the loopback). Under an open-loop load of Generate calls through the balancer (motionctl bench,
# whose channels retry UNAVAILABLE by their service config), replica a is stopped (SIGTERM: it
# drains), kept down, and started again: no call may reach the caller as a failure, and a must
# take calls again once it is back. Then a new generator version is published into the shared
# repository and reloaded on each replica: both serve it, and so does every call through the
# balancer. Needs what scripts/image-check.sh needs; it runs this script at its end.
#   scripts/replicas-check.sh [--no-build] [--rate 200] [--down 10]
#   scripts/replicas-check.sh --no-build --no-retry   the load without client retries (motionctl
#                                                     --no-retry): what reaches callers then
#   scripts/replicas-check.sh --no-build --kill       replica a killed (SIGKILL, calls in flight
#                                                     lost) instead of stopped
set -euo pipefail
# shellcheck source=scripts/image-lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/image-lib.sh"

POD=motion-replicas
MODEL_ROOT=/var/lib/motion/models
WORKERS=16
# Where the balancer finds the replicas (deploy/haproxy/haproxy.cfg reads these).
BALANCER_ENV=(
  MOTION_REPLICA_A=127.0.0.1:50061 MOTION_REPLICA_A_HTTP_HOST=127.0.0.1 MOTION_REPLICA_A_HTTP_PORT=8081
  MOTION_REPLICA_B=127.0.0.1:50062 MOTION_REPLICA_B_HTTP_HOST=127.0.0.1 MOTION_REPLICA_B_HTTP_PORT=8082
)

parse_args() {
  BUILD=1 RATE=200 DOWN_S=10 RETRY=() STOP=(stop -t 30) STOPPED="drained and stopped"
  while (($# > 0)); do
    case $1 in
      --no-build) BUILD=0 ;;
      --no-retry) RETRY=(--no-retry) ;;
      --kill) STOP=(kill --signal KILL) STOPPED=killed ;;
      --rate) RATE=${2:?--rate CALLS_PER_S} && shift ;;
      --down) DOWN_S=${2:?--down SECONDS} && shift ;;
      *) fail "unknown option '$1' (--no-build, --no-retry, --kill, --rate N, --down S)" ;;
    esac
    shift
  done
}

build_images() {
  if ((BUILD == 1)); then
    build_server_and_tools
  fi
  pm image exists "$SERVER_IMAGE" || fail "no $SERVER_IMAGE (run without --no-build)"
  env "${BALANCER_ENV[@]}" haproxy -c -q -f "$REPO_ROOT/deploy/haproxy/haproxy.cfg" ||
    fail "haproxy -c: deploy/haproxy/haproxy.cfg is not valid"
  say "building $BALANCER_IMAGE (deploy/haproxy)"
  nice -n 10 podman --runtime runc --cgroup-manager=cgroupfs build --isolation=chroot --pull=never --format docker \
    --layers -t "$BALANCER_IMAGE" "$REPO_ROOT/deploy/haproxy" >>"$WORK/build.log" 2>&1 ||
    fail "podman build deploy/haproxy failed: $(tail -20 "$WORK/build.log")"
}

# replica NAME N: motiond on 127.0.0.1:5006N (gRPC), :808N (HTTP/JSON), :909N (metrics) of the pod.
replica() {
  local name=$1 n=$2
  pm run -d --pull=never --pod "$POD" --name "$name" --read-only --user 10001:10001 --stop-timeout 30 \
    -v "$WORK/models:$MODEL_ROOT:ro" -v "$WORK/token:/etc/motion/token:ro" \
    -e MOTIOND_MODEL_ROOT="$MODEL_ROOT" -e MOTIOND_AUTH_TOKEN_FILE=/etc/motion/token \
    -e MOTIOND_LISTEN="127.0.0.1:5006$n" -e MOTIOND_HTTP_LISTEN="127.0.0.1:808$n" \
    -e MOTIOND_METRICS_LISTEN="127.0.0.1:909$n" \
    "$SERVER_IMAGE" --max-in-flight=64 --grace=20 >/dev/null 2>>"$WORK/podman.log"
}

start_pod() {
  read -r PORT STATS_PORT < <(free_ports 2)
  ADDR=127.0.0.1:$PORT
  pm pod rm -f "$POD" >/dev/null 2>&1 || true
  pm pod create --name "$POD" -p "127.0.0.1:$PORT:50051" -p "127.0.0.1:$STATS_PORT:8404" >/dev/null
  replica motion-replica-a 1
  replica motion-replica-b 2
  local e env=()
  for e in "${BALANCER_ENV[@]}"; do env+=(-e "$e"); done
  pm run -d --pull=never --pod "$POD" --name motion-balancer --read-only "${env[@]}" "$BALANCER_IMAGE" >/dev/null
  serving_after "$(date +%s.%N)" "$CTL" "$ADDR" 30 >/dev/null || fail "the balancer is not SERVING: $(pm logs motion-balancer 2>&1 | tail -5)"
  { wait_up a 20 && wait_up b 20; } || fail "HAProxy does not see both replicas up: $(stats)"
  say "pod $POD: balancer on $ADDR, replicas a and b up"
}

# HAProxy's statistics (CSV) of the two servers: "<server> <status> <sessions in all>".
stats() {
  curl -sf "http://127.0.0.1:$STATS_PORT/stats;csv" | awk -F, '$1 == "motiond" && ($2 == "a" || $2 == "b") { print $2, $18, $8 }'
}

# wait_up SERVER SECONDS: until HAProxy counts SERVER up.
wait_up() {
  local i
  for ((i = 0; i < $2 * 10; i++)); do
    stats | grep -q "^$1 UP " && return 0
    sleep 0.1
  done
  return 1
}

sessions() { stats | awk -v s="$1" '$1 == s { print $3 }'; }

# Generate at RATE calls/s through the balancer while replica a is stopped for DOWN_S s.
check_failover() {
  local duration=$((DOWN_S + 25)) load t0 stop_s back_s a_before
  say "Generate at $RATE calls/s through the balancer for $duration s${RETRY:+ (${RETRY[*]})};" \
    "replica a ${STOPPED#drained and } at 5 s for $DOWN_S s"
  "$CTL" --addr "$ADDR" "${RETRY[@]}" bench --method generate --rate "$RATE" --workers "$WORKERS" --duration "$duration" \
    >"$WORK/bench.txt" 2>&1 &
  load=$!
  sleep 5
  t0=$SECONDS
  pm "${STOP[@]}" motion-replica-a >/dev/null 2>>"$WORK/podman.log"
  stop_s=$((SECONDS - t0))
  sleep "$DOWN_S"
  a_before=$(sessions a)
  t0=$(date +%s.%N)
  pm start motion-replica-a >/dev/null 2>>"$WORK/podman.log"
  wait_up a 20 || fail "replica a is not up in HAProxy 20 s after its start: $(stats)"
  back_s=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  wait "$load" || true
  cat "$WORK/bench.txt"
  local ok failed
  read -r ok failed < <(sed -n 's/.*: \([0-9]*\) ok, \([0-9]*\) failed,.*/\1 \2/p' "$WORK/bench.txt")
  [[ -n $ok ]] || fail "motionctl bench printed no result: $(cat "$WORK/bench.txt")"
  ((failed == 0)) || fail "$failed of $((ok + failed)) calls reached the caller as failures"
  ((ok >= RATE * duration * 95 / 100)) || fail "only $ok calls in $duration s at $RATE/s"
  (($(sessions a) > a_before)) || fail "replica a took no calls after its restart: $(stats)"
  FAILOVER="$ok calls at $RATE/s, $failed failed; a $STOPPED in $stop_s s, down $DOWN_S s, in HAProxy again ${back_s} s after its start"
  say "failover: $FAILOVER"
}

# Each replica's memory (podman stats: its cgroup's usage) after the load.
report_memory() {
  MEMORY=$(pm stats --no-stream --format '{{.Name}} {{.MemUsage}}' motion-replica-a motion-replica-b 2>/dev/null |
    tr '\n' ';' | sed 's/;$//')
  say "memory after the load: ${MEMORY:-podman stats gave nothing}"
}

# Publishes generator version N+1 into the shared repository and reloads each replica.
check_publish() {
  local dir=$WORK/models/generator-cond before next name versions v
  before=$(served_versions "$CTL" --addr "$ADDR" | awk '$1 == "generator-cond" { print $2 }')
  next=$((before + 1))
  cp -r "$dir/$before" "$dir/.incoming-$next"
  chmod -R a+rX "$dir/.incoming-$next"
  mv "$dir/.incoming-$next" "$dir/$next"
  local n=0
  for name in a b; do
    n=$((n + 1))
    pm exec "motion-replica-$name" motionctl --addr "127.0.0.1:5006$n" --token-file /etc/motion/token reload \
      >/dev/null || fail "reload on replica $name refused"
    v=$(served_versions pm exec "motion-replica-$name" motionctl --addr "127.0.0.1:5006$n" |
      awk '$1 == "generator-cond" { print $2 }')
    [[ $v == "$next" ]] || fail "replica $name serves generator-cond $v after the publish, not $next"
  done
  versions=$(for _ in $(seq 20); do
    "$CTL" --addr "$ADDR" generate --weight heavy --balance balanced --count 1 --out "$WORK/gen-publish" |
      sed -n 's/.* from generator-cond version \([0-9]*\),.*/\1/p'
  done | sort -u | tr '\n' ' ')
  [[ $versions == "$next " ]] || fail "calls through the balancer answered from versions $versions, not only $next"
  say "publish: both replicas serve generator-cond $next (was $before); 20 calls through the balancer: version $next"
}

main() {
  parse_args "$@"
  need_root_and podman runc catatonit debootstrap haproxy curl python3
  WORK=$(mktemp -d /tmp/motion-replicas-check.XXXXXX)
  remove_at_exit "pod $POD" pm pod rm -f "$POD"
  write_containers_conf "$WORK/containers.conf"
  make_base_images
  build_images
  host_clients
  prepare_volume
  start_pod
  check_failover
  report_memory
  check_publish
  say "passed: images of commit $(image_commit "$SERVER_IMAGE"); $FAILOVER"
}

main "$@"
