#!/usr/bin/env bash
# Dynamic batching on against off, interleaved (docs/benchmarks.md, "Dynamic
# batching"): for each round and each client count, a fresh motiond on the
# bundled models with --max-batch 1 (off), then one with --max-batch MAX
# --max-batch-delay-us DELAY, each under `motionctl bench --method generate`
# (closed loop, one motion per call, each call its own seed, --metrics for the
# server's queue/compute split and batch sizes). Prints one line per run:
#   round clients batching motions/s p50_ms p99_ms batch_mean queue_ms compute_ms server_cpu_ms
# server_cpu_ms: motiond's CPU time (user + system, /proc) per motion over the
# run, which a loaded machine disturbs less than the throughput.
#   scripts/batching-bench.sh [--build DIR] [--port P] [--rounds N] [--duration S]
#                             [--clients "1 4 16 32"] [--max-batch 64] [--delay-us 500] [--method generate|classify]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=build/release port=42300 rounds=3 duration=8 clients="1 4 16 32" max_batch=64 delay=500 method=generate
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --port) port=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --clients) clients=$2; shift 2 ;;
    --max-batch) max_batch=$2; shift 2 ;;
    --delay-us) delay=$2; shift 2 ;;
    --method) method=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
mport=$((port + 1))
ctl=("$build/client/motionctl" --addr "127.0.0.1:$port")

# A process's user + system time in clock ticks (/proc/PID/stat fields 14 and 15).
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }

# run CLIENTS MAX_BATCH: one motiond, one bench; prints the bench's output and its CPU ticks.
run() {
  "$build/server/motiond" --listen "127.0.0.1:$port" --metrics-listen "127.0.0.1:$mport" --model-root models \
    --threads 2 --log-level warn --max-batch "$2" --max-batch-delay-us "$delay" >"/tmp/motiond-batching-$port.log" 2>&1 &
  local server=$!
  for _ in $(seq 100); do "${ctl[@]}" health >/dev/null 2>&1 && break; sleep 0.1; done
  local before after
  before=$(cpu_ticks "$server")
  "${ctl[@]}" bench --method "$method" --workers "$1" --duration "$duration" --metrics "127.0.0.1:$mport"
  after=$(cpu_ticks "$server")
  echo "server cpu ticks $((after - before)) at $(getconf CLK_TCK) per second"
  kill "$server"
  wait "$server" 2>/dev/null || true
}

# The numbers of one bench output, on one line.
summarise() {
  awk '/motions\/s|sequences\/s/ {rate=$1}
       /^latency ms/ {p50=$4; p99=$8}
       /^server, per request/ {queue=$6; compute=$14}
       /^server: [0-9]+ batches/ {batch=$5}
       /ok, .* failed/ {calls=$(NF-5)}
       /^server cpu ticks/ {ticks=$4; hz=$6}
       END {printf "%s %s %s %s %s %s %.3f\n", rate, p50, p99, batch, queue, compute, 1e3 * ticks / hz / calls}'
}

echo "round clients batching motions/s p50_ms p99_ms batch_mean queue_ms compute_ms server_cpu_ms (load $(cut -d' ' -f1-3 /proc/loadavg))"
for r in $(seq "$rounds"); do
  for c in $clients; do
    for mb in 1 "$max_batch"; do
      label=off
      [[ $mb == 1 ]] || label="max-batch=$mb"
      echo "$r $c $label $(run "$c" "$mb" | summarise)"
    done
  done
done
echo "(load $(cut -d' ' -f1-3 /proc/loadavg))"
