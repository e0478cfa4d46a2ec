#!/usr/bin/env bash
# Classifiers on body-tracker input (docs/point-sets.md): the served
# marker-trained models and the shipped models of each tracker's point set
# (models/classifier-TASK-SET, scripts/train-tracker-models.sh), evaluated on
# the second validation corpus (13 people none of them saw) as skin markers
# and as each tracker at 30 and 15 Hz with the default tracker effects; then,
# for the tracker models, accuracy against the tracker's noise (0-6 cm) and
# its rate (10-120 Hz). scripts/tracker-accuracy-plot.py draws the sweep.
# One JSON object per line in docs/results/tracker-accuracy.jsonl.
#   scripts/tracker-accuracy.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=docs/results/tracker-accuracy.jsonl
: >"$out"
tasks=(weight balance strategy)
sets=(kinect-v2 mediapipe-pose)

# One evaluation as a JSON line: the model's origin, the input's point set and tracker settings, the figures.
evaluate() {
  local trained_on=$1 checkpoint=$2 input=$3
  shift 3
  "$lab" eval classifier --model "$checkpoint" --corpus validation-2 --point-set "$input" --threads "$threads" \
    --json "$@" 2>/dev/null | python3 -c '
import json, sys
d = json.load(sys.stdin)
settings = sys.argv[3:]
print(json.dumps({"task": d["task"], "trained_on": sys.argv[1], "input": sys.argv[2],
                  "tracker_settings": " ".join(settings), "accuracy": d["accuracy"], "n": d["n"],
                  "rejected_trials": d["rejected_trials"]}))' "$trained_on" "$input" "$@" | tee -a "$out"
}

for task in "${tasks[@]}"; do
  markers=models/classifier-$task
  evaluate markers "$markers" markers
  for set in "${sets[@]}"; do
    for rate in 30 15; do
      evaluate markers "$markers" "$set" --tracker-rate "$rate"
      evaluate "$set" models/classifier-$task-$set "$set" --tracker-rate "$rate"
    done
    evaluate "$set" models/classifier-$task-$set markers
  done
done

for task in "${tasks[@]}"; do
  for set in "${sets[@]}"; do
    for noise in 0 0.01 0.02 0.03 0.04 0.06; do
      evaluate "$set" models/classifier-$task-$set "$set" --tracker-noise "$noise" --tracker-max-noise 0.2
    done
    for rate in 10 20 60 120; do
      evaluate "$set" models/classifier-$task-$set "$set" --tracker-rate "$rate"
    done
  done
done
echo "-> $out" >&2
