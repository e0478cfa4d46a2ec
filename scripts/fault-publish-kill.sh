#!/usr/bin/env bash
# SIGKILL during a publish, scripted (docs/reliability.md).
#   scripts/fault-publish-kill.sh --mode train|lab [--rounds N] [--build DIR] [--seed S]
# --mode train  motiond runs `motionctl train --target balance --publish` (every
#               other round with --force, else through the promotion gate, which
#               refuses a model trained on its reference corpus and stores it as
#               a candidate) and is killed;
# --mode lab    `motion-lab publish generator --truncation T --no-eval` (every
#               other round with --force, else as a candidate) is killed.
# Rounds cycle through the fault points of core/io/fault_point.h
# (MOTION_FAULT_POINT=<point>: the process kills itself exactly there), forced
# and gated in turn, and, every third round, a SIGKILL sent from outside at a
# random moment of the run (uniform over 30-110 % of an unkilled run's
# duration, measured first).
# After every kill:
#   - `motion-lab check-models` on the repository: every version loads, no
#     version folder is incomplete, versions.json parses (staging folders allowed);
#   - the version count grew by 0 or 1;
#   - motiond starts and is SERVING, has removed the abandoned staging folders,
#     and serves the model at a version no older than before the round, and
#     the new version when a forced publish got its folder in place.
# Prints one line per round and a summary; exits 1 at the first broken round.
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode="" rounds=30 build=$repo_root/build/ci seed=1
while (($#)); do
  case $1 in
    --mode) mode=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    -h | --help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
[[ $mode == train || $mode == lab ]] || { echo "--mode train|lab is required" >&2; exit 2; }
DEPLOY_TEST=fault-$mode
source "$repo_root/tests/deploy/lib.sh"
motiond=$build/server/motiond motionctl=$build/client/motionctl lab=$build/tools/motion-lab
for exe in "$motiond" "$motionctl" "$lab"; do [[ -x $exe ]] || fail "$exe is missing: build the targets motiond motionctl motion-lab"; done
RANDOM=$seed
watchdog $((120 + 60 * rounds))  # stops the script and its servers before ctest's timeout

points=(publish.staging-created publish.checkpoint-written publish.files-written publish.ready-to-rename
  publish.renamed atomic-file.synced:1 atomic-file.synced:2 atomic-file.synced:3)
if [[ $mode == train ]]; then model=classifier-balance; else model=generator-cond; fi
repo=$WORK/models
mkdir -p "$repo"
cp -a "$repo_root/models/$model" "$repo/"
reference_seed=""
if [[ $mode == train ]]; then
  reference_seed=$(sed -n 's/.*"seed": *\([0-9]*\).*/\1/p' "$repo/$model/reference.json" | head -n1)
  [[ -n $reference_seed ]] || fail "no reference corpus seed in $repo/$model/reference.json"
fi
ctl() { "$motionctl" --addr "$GRPC_ADDR" --deadline 120 "$@"; }
served() { ctl models | awk -v m="$model" '$1 == m {sub(/^v/, "", $3); print $3}'; }
version_count() { find "$repo/$model" -mindepth 1 -maxdepth 1 -type d -regex '.*/[0-9]+' | wc -l; }
staging_count() { find "$repo/$model" -mindepth 1 -maxdepth 1 -type d -name '.staging-*' | wc -l; }

# The run that gets killed, in the background: sets RUN_PID (the process the kill lands in) and
# CLIENT_PID (the process to wait for). $1: "force" or "gate".
start_run() {
  local force=()
  [[ $1 == force ]] && force=(--force)
  if [[ $mode == train ]]; then
    # The gate's rounds train on the reference corpus: refused, whatever the figures.
    local seed=()
    [[ $1 == gate ]] && seed=(--corpus-seed "$reference_seed")
    ctl --token-file "$WORK/token" train --target balance --participants 2 --epochs 2 --publish "${force[@]}" \
      "${seed[@]}" >"$WORK/run.log" 2>&1 &
    CLIENT_PID=$!
    RUN_PID=$MOTIOND_PID
  else
    local truncation
    truncation=$(printf '0.%d' $((5 + RANDOM % 5)))
    "$lab" publish generator --model "$repo/$model" --truncation "$truncation" --no-eval --out "$repo/$model" \
      "${force[@]}" >"$WORK/run.log" 2>&1 &
    CLIENT_PID=$!
    RUN_PID=$CLIENT_PID
  fi
}

# Waits up to 300 s for the client to end; returns its exit code.
wait_client() {
  local i rc=0
  for ((i = 0; i < 3000; i++)); do kill -0 "$CLIENT_PID" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$CLIENT_PID" 2>/dev/null && { kill -KILL "$CLIENT_PID"; fail "the run did not end within 300 s"; }
  { wait "$CLIENT_PID"; } 2>/dev/null || rc=$?
  return "$rc"
}

# motiond on the repository (train mode: the server that runs the training; lab mode: the one
# checked after the kill). The environment's MOTION_FAULT_POINT reaches it.
serve() { start_motiond "$motiond" "$motionctl" "$repo" --auth-token-file "$WORK/token"; }
echo "fault-test-token" >"$WORK/token"

# One unkilled run (forced: it publishes) to time the random kills.
serve
before=$(served)
t0=$(date +%s.%N)
start_run force
wait_client || fail "the unkilled run failed: $(tail -n 5 "$WORK/run.log")"
duration=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
stop_pid "$MOTIOND_PID"
say "unkilled run: $(printf '%.1f' "$duration") s, served $model v$before before it"

fired=0 outside=0 late=0
for ((round = 1; round <= rounds; round++)); do
  gate=gate
  point="" delay=""
  if ((round % 3 == 0)); then
    ((round % 2)) && gate=force
    delay=$(awk -v d="$duration" -v r="$RANDOM" 'BEGIN {printf "%.2f", d * (0.3 + 0.8 * r / 32767)}')
  else
    # Point rounds go through the points in turn, alternating force and gate, the other way round on every
    # second pass, so each point is hit on both paths.
    index=$((round - 1 - (round - 1) / 3))
    point=${points[$((index % ${#points[@]}))]}
    (((index + index / ${#points[@]}) % 2)) || gate=force
    # The third atomic write (versions.json: the candidate's labels) happens on the gate's path only.
    [[ $point == atomic-file.synced:3 ]] && gate=gate
  fi
  versions_before=$(version_count)
  if [[ $mode == train ]]; then
    MOTION_FAULT_POINT=$point
    [[ -n $point ]] && export MOTION_FAULT_POINT
    serve
    unset MOTION_FAULT_POINT
    served_before=$(served)
    start_run "$gate"
  else
    serve
    served_before=$(served)
    stop_pid "$MOTIOND_PID"
    MOTION_FAULT_POINT=$point
    [[ -n $point ]] && export MOTION_FAULT_POINT
    start_run "$gate"
    unset MOTION_FAULT_POINT
  fi
  if [[ -n $delay ]]; then
    sleep "$delay"
    if kill -KILL "$RUN_PID" 2>/dev/null; then
      outside=$((outside + 1))
    else
      delay="$delay (ended before)"
      late=$((late + 1))
    fi
  fi
  client_rc=0
  wait_client || client_rc=$?
  if [[ -n $point ]]; then
    if ! grep -q "fault point ${point%%:*}" "$WORK/run.log" "$MOTIOND_LOG" 2>/dev/null; then
      fail "round $round: fault point $point was not reached (client exit $client_rc): $(tail -n 3 "$WORK/run.log")"
    fi
    fired=$((fired + 1))
  fi
  if [[ $mode == train ]]; then
    kill -KILL "$MOTIOND_PID" 2>/dev/null || true
    { wait "$MOTIOND_PID"; } 2>/dev/null || true
  fi
  sleep 0.2

  "$lab" check-models "$repo" >"$WORK/check.txt" 2>&1 || fail "round $round: check-models: $(cat "$WORK/check.txt")"
  versions_after=$(version_count)
  grew=$((versions_after - versions_before))
  ((grew == 0 || grew == 1)) || fail "round $round: the version count went from $versions_before to $versions_after"
  staging_left=$(staging_count)
  serve
  served_after=$(served)
  [[ $(staging_count) == 0 ]] || fail "round $round: motiond left $(staging_count) staging folders"
  [[ -n $served_after ]] || fail "round $round: $model is not served after the restart"
  ((served_after >= served_before)) ||
    fail "round $round: the served version went back from v$served_before to v$served_after"
  # A forced publish whose folder is in place serves the new version after the restart (whatever earlier
  # kills left in versions.json).
  newest=$(find "$repo/$model" -mindepth 1 -maxdepth 1 -type d -regex '.*/[0-9]+' -printf '%f\n' | sort -n | tail -n1)
  if [[ $gate == force ]] && ((grew == 1 && served_after != newest)); then
    fail "round $round: the forced publish of v$newest completed but v$served_after is served"
  fi
  stop_pid "$MOTIOND_PID"
  printf '[%s] round %2d %-5s %-30s client exit %3s  versions %d -> %d  staging left %d  served v%s -> v%s\n' \
    "$DEPLOY_TEST" "$round" "$gate" "${point:-kill after ${delay}}" "$client_rc" "$versions_before" \
    "$versions_after" "$staging_left" "$served_before" "$served_after"
done
say "passed: $rounds rounds ($fired at fault points, $outside killed from outside, $late ended before the outside kill), every version loads," \
  "motiond serving after each; $(version_count) versions on disk"
