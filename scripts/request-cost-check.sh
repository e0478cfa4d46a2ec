#!/usr/bin/env bash
# The hostile Generate requests of docs/reliability.md against a built motiond on the bundled models:
# status, wall time and motiond's peak RSS (VmHWM) after each (docs/reliability.md).
#   scripts/request-cost-check.sh [BUILD_DIR]     default build/ci (targets motiond, motionctl)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=${1:-build/ci}
tmp=$(mktemp -d)
port=$((30000 + RANDOM % 20000))
"$bin/server/motiond" --listen 127.0.0.1:$port --metrics-listen "" --model-root models --threads 2 >"$tmp/motiond.log" 2>&1 &
pid=$!
trap 'kill -TERM $pid; wait $pid || true; rm -rf "$tmp"' EXIT
for _ in $(seq 1 100); do "$bin/client/motionctl" --addr 127.0.0.1:$port --deadline 1 health >/dev/null 2>&1 && break; sleep 0.2; done
echo "start: VmHWM $(grep VmHWM /proc/$pid/status | awk '{print $2}') kB"
for req in "1024 1000" "64 1000" "16 1000" "1024 0"; do
  set -- $req
  t0=$(date +%s.%N)
  rc=0
  "$bin/client/motionctl" --addr 127.0.0.1:$port --deadline 120 generate --weight heavy --balance balanced --count $1 --rate $2 --out "$tmp/gen" --format csv >"$tmp/out" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  printf 'count %4d rate %4d Hz: exit %d in %.2f s, VmHWM %s kB: %s\n' $1 $2 $rc "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" "$(grep VmHWM /proc/$pid/status | awk '{print $2}')" "$(tail -n1 "$tmp/out" | cut -c1-260)"
done
grep -c "method=Generate" "$tmp/motiond.log" || true
grep "method=Generate" "$tmp/motiond.log" | cut -c1-200
