#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: installs the dependencies,
# builds the `release` preset, starts motiond on the bundled models
# (models/), and drives it with motionctl: health, the model list, and a
# classification of simulated carries (written by `motion-lab synth`, read
# back as a lab's Vicon CSV files). Generation runs too once a generator model
# is bundled (models/generator-*), over gRPC with motionctl and over the
# HTTP/JSON API with curl, and once with a destination and table heights as a
# rigged glTF clip at 60 fps. The server is stopped (SIGTERM, graceful) at the
# end.
#   scripts/run.sh [--port N] [--metrics-port N] [--http-port N]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
port=50051
metrics_port=9464
http_port=8080
while (($#)); do
  case "$1" in
    --port) port=$2; shift 2 ;;
    --metrics-port) metrics_port=$2; shift 2 ;;
    --http-port) http_port=$2; shift 2 ;;
    *) echo "usage: scripts/run.sh [--port N] [--metrics-port N] [--http-port N]" >&2; exit 2 ;;
  esac
done

scripts/install-deps.sh
cmake --preset release
cmake --build --preset release --target motiond motionctl motion-lab
bin=build/release
addr=127.0.0.1:$port
mkdir -p build/run/data

http=http://127.0.0.1:$http_port
echo "== starting motiond on $addr (metrics on 127.0.0.1:$metrics_port, HTTP/JSON on $http), models from models/"
"$bin/server/motiond" --listen "$addr" --metrics-listen "127.0.0.1:$metrics_port" --http-listen "127.0.0.1:$http_port" \
  --model-root models --data-root build/run/data &
server=$!
trap 'kill -TERM $server 2>/dev/null; wait $server 2>/dev/null || true' EXIT

for _ in $(seq 1 100); do
  "$bin/client/motionctl" --addr "$addr" --deadline 1 health >/dev/null 2>&1 && break
  kill -0 $server 2>/dev/null || { echo "motiond exited" >&2; exit 1; }
  sleep 0.2
done
ctl() { echo "== motionctl $*"; "$bin/client/motionctl" --addr "$addr" "$@"; }
ctl health
ctl models

# Three simulated carries of a participant the models never saw (another corpus seed).
"$bin/tools/motion-lab" synth --out build/run/demo-corpus --participants 1 --seed 4242
# Three varied trials whose weight is one the weight model knows (heavy or heaviest).
mapfile -t rows < <(awk -F, 'NR > 1 && ($4 == "heavy" || $4 == "heaviest")' build/run/demo-corpus/manifest.csv |
  awk 'NR % 9 == 1' | head -n 3)
files=()
for row in "${rows[@]}"; do files+=("build/run/demo-corpus/${row##*,}"); done
echo "== true labels (trial_id,participant,size,weight,balance,orientation,strategy,file):"
printf '   %s\n' "${rows[@]}"
ctl classify "${files[@]}" || echo "== (a rejected trial is reported above, e.g. one without C7 as the study dropped; the others were classified)"

if ls -d models/generator-* >/dev/null 2>&1; then
  ctl generate --weight heavy --balance balanced --seed 42 --count 2 --out build/run/generated --format csv
  echo "== curl -X POST $http/v1/generate (the same request over HTTP/JSON; docs/http.md)"
  curl -sS -X POST "$http/v1/generate" -H 'Content-Type: application/json' \
    -d '{"labels": {"weight": "heavy", "balance": "balanced"}, "seed": "42", "count": 2}' -o build/run/generated.json
  python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); s = r["sequences"]
print("   %d motions of %d frames at %.2f Hz from %s version %s" % (len(s), s[0]["frames"], s[0]["frameRateHz"],
      r["modelName"], r["modelVersion"]))' build/run/generated.json
  # A game's request: the bowl put down 2 m ahead and 0.5 m left on a 0.9 m table, as a rigged clip at 60 fps.
  ctl generate --weight heavy --balance balanced --seed 42 --count 1 --to 2.0,0.5 --heights 0.7,0.9 --size L \
    --format glb --fps 60 --out build/run/placed
fi
echo "== done; stopping motiond"
