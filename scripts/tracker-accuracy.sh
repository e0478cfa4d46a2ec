#!/usr/bin/env bash
# Classifiers on body-tracker input (docs/point-sets.md): the served
# marker-trained models and models trained on each tracker's simulated
# corpus, evaluated on the second validation corpus (13 people none of them
# saw) as skin markers and as each tracker at 30 and 15 Hz with the default
# tracker effects; then, for the tracker-trained models, accuracy against the
# tracker's noise (0-6 cm) and its rate (10-120 Hz). Every tracker-trained
# model uses the bundled models' recipe (scripts/train-models.sh) on the
# default corpus simulated as that tracker; nothing is published.
# One JSON object per line in docs/results/tracker-accuracy.jsonl.
#   scripts/tracker-accuracy.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=docs/results/tracker-accuracy.jsonl
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: >"$out"
tasks=(weight balance strategy)
sets=(kinect-v2 mediapipe-pose)

# The checkpoint a default motiond serves for classifier-TASK.
served_checkpoint() {
  "$lab" check-models models --json | python3 -c '
import json, sys
folder = next(m for m in json.load(sys.stdin)["models"] if m["model"] == sys.argv[1])
print("models/%s/%d/model.ckpt" % (sys.argv[1], folder["default_version"]))' "classifier-$1"
}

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

for set in "${sets[@]}"; do
  for task in "${tasks[@]}"; do
    start=$SECONDS
    "$lab" train classifier --task "$task" --epochs 400 --augment all --augment-factor 10 --patience 100 --seed 1 \
      --threads "$threads" --point-set "$set" --out "$work/$task-$set.ckpt" >"$work/$task-$set.log" 2>&1
    echo "trained $task on $set in $((SECONDS - start)) s: $(tail -n 1 "$work/$task-$set.log" | cut -c1-120)" >&2
  done
done

for task in "${tasks[@]}"; do
  markers=$(served_checkpoint "$task")
  evaluate markers "$markers" markers
  for set in "${sets[@]}"; do
    for rate in 30 15; do
      evaluate markers "$markers" "$set" --tracker-rate "$rate"
      evaluate "$set" "$work/$task-$set.ckpt" "$set" --tracker-rate "$rate"
    done
    evaluate "$set" "$work/$task-$set.ckpt" markers
  done
done

for task in "${tasks[@]}"; do
  for set in "${sets[@]}"; do
    for noise in 0 0.01 0.02 0.03 0.04 0.06; do
      evaluate "$set" "$work/$task-$set.ckpt" "$set" --tracker-noise "$noise" --tracker-max-noise 0.2
    done
    for rate in 10 20 60 120; do
      evaluate "$set" "$work/$task-$set.ckpt" "$set" --tracker-rate "$rate"
    done
  done
done
echo "-> $out" >&2
