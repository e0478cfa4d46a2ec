#!/usr/bin/env bash
# End-to-end check of motion-lab as users run it: synthesise a small corpus,
# inspect a trial, train a classifier for one epoch, evaluate it with --json.
# Fails on any non-zero exit or missing JSON key.
#   tests/tools/motion_lab_smoke.sh MOTION_LAB_BINARY
set -euo pipefail
lab=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$lab" synth --out "$dir/corpus" --participants 2 --seed 3 2>/dev/null
# A glob, not `ls | head`: under pipefail, ls killed by SIGPIPE would fail the test at random.
trials=("$dir"/corpus/P*.csv)
test "${#trials[@]}" -eq 132
first=${trials[0]}
inspect=$("$lab" inspect "$first" --json)
for key in rate_hz frames markers gaps window; do
  grep -q "\"$key\"" <<<"$inspect" || { echo "inspect --json lacks $key: $inspect" >&2; exit 1; }
done
"$lab" train classifier --data "$dir/corpus" --task balance --split lpo --held-out 1 --epochs 1 \
  --augment-factor 2 --out "$dir/model.ckpt" >/dev/null 2>&1
eval_json=$("$lab" eval classifier --model "$dir/model.ckpt" --data "$dir/corpus" --json 2>/dev/null)
for key in task classes n accuracy confusion; do
  grep -q "\"$key\"" <<<"$eval_json" || { echo "eval --json lacks $key: $eval_json" >&2; exit 1; }
done
grep -q '"task":"balance"' <<<"$eval_json"
echo "motion-lab smoke test passed"
