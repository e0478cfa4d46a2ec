# shellcheck shell=bash
# Helpers for the deployment tests (sourced, bash). Every process a test
# starts is registered with `track` and stopped on exit, also when the test
# fails, is interrupted or runs into its own deadline (watchdog).
set -euo pipefail

DEPLOY_TEST=${DEPLOY_TEST:-$(basename "$0" .sh)}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/motion-${DEPLOY_TEST}.XXXXXX")
tracked_pids=()
watchdog_pid=""

say() { echo "[$DEPLOY_TEST +${SECONDS}s] $*"; }
fail() {
  echo "[$DEPLOY_TEST] FAIL: $*" >&2
  exit 1
}

# need CMD WHY: fail (never skip) when a tool the test needs is missing.
need() {
  command -v "$1" >/dev/null 2>&1 ||
    fail "'$1' is not installed ($2); scripts/install-deps.sh installs it"
}

track() { tracked_pids+=("$1"); }

# stop PID [SECONDS]: SIGTERM, then SIGKILL after SECONDS (default 15).
stop_pid() {
  local pid=$1 wait_s=${2:-15} i
  kill -0 "$pid" 2>/dev/null || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < wait_s * 10; i++)); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null || true
}

cleanup() {
  local rc=$? i
  trap - EXIT INT TERM
  for ((i = ${#tracked_pids[@]} - 1; i >= 0; i--)); do stop_pid "${tracked_pids[i]}"; done
  if [[ -n $watchdog_pid ]]; then kill "$watchdog_pid" 2>/dev/null || true; fi
  if ((rc != 0)) && [[ -n ${KEEP_DEPLOY_TEST_DIR:-} ]]; then
    echo "[$DEPLOY_TEST] kept $WORK" >&2
  else
    rm -rf "$WORK"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'echo "[$DEPLOY_TEST] FAIL: terminated (deadline?)" >&2; exit 143' TERM

# watchdog SECONDS: the test ends itself (SIGTERM -> cleanup) after SECONDS,
# before ctest's TIMEOUT would kill it and leave its servers running.
watchdog() {
  local self=$$
  (
    trap 'kill "$sleeper" 2>/dev/null; exit 0' TERM
    sleep "$1" &
    sleeper=$!
    wait "$sleeper"
    kill -TERM "$self"
  ) </dev/null >/dev/null 2>&1 &
  watchdog_pid=$!
}

# shellcheck source=scripts/ports-lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/ports-lib.sh"

# tail_log FILE: the end of a log, for failure messages.
tail_log() { tail -n 30 "$1" 2>/dev/null | sed 's/^/    | /' >&2 || true; }

# start_motiond MOTIOND MOTIONCTL MODEL_ROOT [--http] [FLAG...]
# Starts motiond on two free loopback ports, three with --http (the HTTP/JSON
# API's), retrying with new ports when one was taken in between, and waits up
# to 60 s (ASan builds start slowly) for its gRPC health to be SERVING. Sets
# MOTIOND_PID, GRPC_ADDR, METRICS_ADDR, HTTP_PORT (with --http), MOTIOND_LOG.
start_motiond() {
  local motiond=$1 motionctl=$2 root=$3
  shift 3
  local attempt g m h t0 status http=()
  [[ ${1:-} == --http ]] && { http=(--http-listen); shift; }
  # Only the flags given here: no MOTIOND_* from the caller's environment.
  local v
  for v in $(compgen -e MOTIOND_ || true); do unset "$v"; done
  for attempt in 1 2 3 4 5; do
    read -r g m h < <(free_ports 3)
    ((${#http[@]})) && { HTTP_PORT=$h; http=(--http-listen "127.0.0.1:$h"); }
    MOTIOND_LOG="$WORK/motiond.$attempt.log"
    "$motiond" --listen "127.0.0.1:$g" --metrics-listen "127.0.0.1:$m" "${http[@]}" --model-root "$root" \
      --threads 1 --grace 2 "$@" </dev/null >"$MOTIOND_LOG" 2>&1 &
    MOTIOND_PID=$!
    track "$MOTIOND_PID"
    GRPC_ADDR="127.0.0.1:$g"
    METRICS_ADDR="127.0.0.1:$m"
    t0=$SECONDS
    while ((SECONDS - t0 < 60)); do
      if ! kill -0 "$MOTIOND_PID" 2>/dev/null; then
        if grep -q "cannot listen\|cannot serve" "$MOTIOND_LOG"; then
          say "port $g or $m was taken; retrying with others"
          continue 2
        fi
        tail_log "$MOTIOND_LOG"
        fail "motiond exited during startup (log above)"
      fi
      status=$("$motionctl" --addr "$GRPC_ADDR" --deadline 2 health 2>/dev/null || true)
      if [[ $status == SERVING ]]; then
        say "motiond pid $MOTIOND_PID SERVING on $GRPC_ADDR, metrics $METRICS_ADDR after $((SECONDS - t0)) s"
        return 0
      fi
      sleep 0.25
    done
    tail_log "$MOTIOND_LOG"
    fail "motiond on $GRPC_ADDR was not SERVING after 60 s (last health: '${status}')"
  done
  fail "could not find free ports for motiond in 5 attempts"
}
