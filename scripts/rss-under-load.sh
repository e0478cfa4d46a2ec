#!/usr/bin/env bash
# Resident memory of one motiond under saturating load (docs/benchmarks.md):
# starts motiond on the bundled models, runs a generate and a classify
# `motionctl bench` (4 workers each) for DURATION seconds, and prints every
# 10 s: seconds, motiond's VmRSS (kB), its thread count and the gauge
# motion_buffer_cache_bytes. Extra arguments go to motiond.
#   scripts/rss-under-load.sh [--build DIR] [--port P] [--duration S] [--max-growth PCT] [-- motiond flags...]
# --max-growth PCT: the soak check (docs/reliability.md, item 10): exits 1 when
# any sample after the first minute is more than PCT % above the sample at 60 s.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=build/release port=42100 duration=600 max_growth=""
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --port) port=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --max-growth) max_growth=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
mport=$((port + 1))
"$build/server/motiond" --listen "127.0.0.1:$port" --metrics-listen "127.0.0.1:$mport" --model-root models \
  --threads 2 "$@" >"/tmp/motiond-rss-$port.log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
sleep 3
ctl=("$build/client/motionctl" --addr "127.0.0.1:$port")
"${ctl[@]}" bench --workers 4 --duration "$duration" --method generate >&2 &
gen=$!
"${ctl[@]}" bench --workers 4 --duration "$duration" --method classify >&2 &
cls=$!
echo "seconds rss_kb threads buffer_cache_bytes"
t=0 first_minute_kb="" peak_kb=0 peak_t=0
while kill -0 "$gen" 2>/dev/null; do
  cache=$(curl -s "127.0.0.1:$mport/metrics" | awk '/^motion_buffer_cache_bytes/{print $2}')
  rss=$(awk '/VmRSS/{print $2}' "/proc/$server/status")
  echo "$t $rss $(ls "/proc/$server/task" | wc -l) ${cache:-?}"
  ((t == 60)) && first_minute_kb=$rss
  if ((t > 60 && rss > peak_kb)); then peak_kb=$rss peak_t=$t; fi
  sleep 10
  t=$((t + 10))
done
wait "$gen" "$cls"
kill -TERM "$server"
rc=0
wait "$server" || rc=$?
trap - EXIT
echo "motiond exit $rc"
if [[ -n $max_growth ]]; then
  [[ -n $first_minute_kb ]] || { echo "soak: shorter than a minute, nothing to compare" >&2; exit 1; }
  growth=$(awk -v a="$first_minute_kb" -v b="$peak_kb" 'BEGIN {printf "%.1f", 100 * (b - a) / a}')
  echo "soak: RSS at 60 s ${first_minute_kb} kB, highest after it ${peak_kb} kB at ${peak_t} s: ${growth} % (limit ${max_growth} %)"
  awk -v g="$growth" -v m="$max_growth" 'BEGIN {exit !(g <= m)}' || { echo "soak: FAILED, RSS grew past the limit"; exit 1; }
  echo "soak: passed"
fi
