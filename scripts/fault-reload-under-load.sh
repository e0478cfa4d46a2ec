#!/usr/bin/env bash
# A reload loop under Generate load (docs/reliability.md).
#   scripts/fault-reload-under-load.sh [--duration S] [--workers N] [--build DIR] [-- MOTIOND FLAGS...]
# motiond (by default with --max-in-flight 4, so that 8 workers overrun its
# queue) serves a copy of generator-cond while `motionctl bench --method
# generate` keeps N workers (default 8) calling for S seconds (default 120).
# Meanwhile, in a loop: a new version is published the operator's way (a copy
# of the newest good version staged beside the model folder and renamed in),
# every third one broken (a half checkpoint); the server is told by
# ReloadModels and by SIGHUP in turn; after each reload the served version
# (ListModels) and the version a probe Generate is answered by are read.
# Passes when:
#   - every bench call ended OK or RESOURCE_EXHAUSTED (the queue's refusal);
#   - the served version and the probe's version never went back;
#   - a good new version was served after its reload, a broken one never.
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
duration=120 workers=8 build=$repo_root/build/ci
while (($#)); do
  case $1 in
    --duration) duration=$2; shift 2 ;;
    --workers) workers=$2; shift 2 ;;
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    -h | --help) sed -n '2,16p' "$0"; exit 0 ;;
    --) shift; break ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
DEPLOY_TEST=fault-reload
source "$repo_root/tests/deploy/lib.sh"
motiond=$build/server/motiond motionctl=$build/client/motionctl
model=generator-cond
watchdog $((240 + duration * 2))  # stops the script and its servers before ctest's timeout
repo=$WORK/models
mkdir -p "$repo"
cp -a "$repo_root/models/$model" "$repo/"
echo "fault-test-token" >"$WORK/token"
((${#@})) || set -- --max-in-flight 4
start_motiond "$motiond" "$motionctl" "$repo" --auth-token-file "$WORK/token" "$@"
ctl() { "$motionctl" --addr "$GRPC_ADDR" --deadline 60 "$@"; }
served() { ctl models | awk -v m="$model" '$1 == m {sub(/^v/, "", $3); print $3}'; }
# The version one Generate is answered by; retried while the server refuses it as saturated.
probe() {
  local i out
  for ((i = 0; i < 100; i++)); do
    out=$(ctl generate --weight heavy --balance balanced --count 1 --out "$WORK/probe" --format json 2>&1) || true
    if [[ $out == *"resource exhausted"* ]]; then
      sleep 0.05
      continue
    fi
    sed -n 's/.* from generator-cond version \([0-9]*\),.*/\1/p' <<<"$out"
    return 0
  done
}
newest_on_disk() { find "$repo/$model" -mindepth 1 -maxdepth 1 -type d -regex '.*/[0-9]+' -printf '%f\n' | sort -n | tail -n1; }

ctl bench --method generate --workers "$workers" --duration "$duration" >"$WORK/bench.txt" 2>&1 &
bench=$!
track "$bench"
good=$(served)
last_probe=$(probe)
[[ -n $good && -n $last_probe ]] || fail "no served version or probe answer before the loop"
say "bench: $workers workers for $duration s; serving v$good"
reloads=0 sighups=0 broken=0 published=0
while kill -0 "$bench" 2>/dev/null; do
  next=$(($(newest_on_disk) + 1))
  cp -a "$repo/$model/$good" "$repo/.staged-$next"
  is_broken=$((next % 3 == 0))
  if ((is_broken)); then
    head -c 100000 "$repo/$model/$good/model.ckpt" >"$repo/.staged-$next/model.ckpt"
  fi
  mv "$repo/.staged-$next" "$repo/$model/$next"
  if (((reloads + sighups) % 2)); then
    kill -HUP "$MOTIOND_PID"
    sighups=$((sighups + 1))
    expect=$((is_broken ? good : next))
    for ((i = 0; i < 100; i++)); do
      [[ $(served) == "$expect" ]] && break
      sleep 0.1
    done
  else
    rc=0
    ctl --token-file "$WORK/token" reload >/dev/null 2>&1 || rc=$?
    ((rc == (is_broken ? 5 : 0))) || fail "reload after publishing v$next (broken: $is_broken) exited $rc"
    reloads=$((reloads + 1))
  fi
  now=$(served)
  if ((is_broken)); then
    [[ $now == "$good" ]] || fail "after the broken v$next, serving v$now instead of v$good"
    broken=$((broken + 1))
  else
    [[ $now == "$next" ]] || fail "after publishing v$next, serving v$now"
    good=$next
    published=$((published + 1))
  fi
  p=$(probe)
  [[ -n $p ]] || fail "the probe Generate failed after v$next"
  ((p >= last_probe)) || fail "the probe was answered by v$p after v$last_probe"
  last_probe=$p
done
wait "$bench" || fail "bench failed: $(cat "$WORK/bench.txt")"
cat "$WORK/bench.txt"
bad=$(grep -E '^  [0-9]+ x ' "$WORK/bench.txt" | grep -v ' x resource exhausted: ' || true)
[[ -z $bad ]] || fail "bench calls ended other than OK or RESOURCE_EXHAUSTED: $bad"
grep -q " ok, " "$WORK/bench.txt" || fail "bench printed no result"
say "passed: $published good versions served and $broken broken ones refused ($reloads ReloadModels," \
  "$sighups SIGHUP) under $workers Generate workers; the served and answering versions never went back"
