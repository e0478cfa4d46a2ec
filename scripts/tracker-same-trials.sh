#!/usr/bin/env bash
# The shipped classifiers on the very same trials as markers and as each body
# tracker (docs/point-sets.md): every task's served markers model on the
# second validation corpus (13 people none of the models saw) as skin
# markers, and each tracker's shipped model (models/classifier-TASK-SET) on
# the same corpus simulated as that tracker at 30 and at 15 Hz with the
# default effects. A tracker's drops and lost limbs leave some trials with a
# gap at a sampled frame, which the preprocessing refuses; the figures here
# are on the trials both the markers and the tracker input kept (the pair),
# and on the trials all five inputs kept, so each comparison is on the same
# carries. One JSON object per line in docs/results/tracker-same-trials.jsonl.
#   scripts/tracker-same-trials.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=docs/results/tracker-same-trials.jsonl
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
tasks=(weight balance strategy)
inputs=("markers markers" "kinect-v2 30" "kinect-v2 15" "mediapipe-pose 30" "mediapipe-pose 15")

for task in "${tasks[@]}"; do
  for input in "${inputs[@]}"; do
    read -r set rate <<<"$input"
    start=$SECONDS
    if [[ $set == markers ]]; then
      model=models/classifier-$task
      extra=()
    else
      model=models/classifier-$task-$set
      extra=(--point-set "$set" --tracker-rate "$rate")
    fi
    "$lab" eval classifier --model "$model" --corpus validation-2 --threads "$threads" --json "${extra[@]}" \
      --trials-out "$work/$task-$set-$rate.csv" >"$work/$task-$set-$rate.json"
    echo "evaluated $task on $set $rate in $((SECONDS - start)) s" >&2
  done
done

python3 - "$work" "$out" "${tasks[@]}" <<'EOF'
import csv, json, sys
work, out, tasks = sys.argv[1], sys.argv[2], sys.argv[3:]
inputs = ["markers-markers", "kinect-v2-30", "kinect-v2-15", "mediapipe-pose-30", "mediapipe-pose-15"]
with open(out, "w") as f:
    for task in tasks:
        rows = {i: {r["id"]: r for r in csv.DictReader(open(f"{work}/{task}-{i}.csv"))} for i in inputs}
        common = set.intersection(*(set(r) for r in rows.values()))
        accuracy = lambda i, ids: round(sum(rows[i][t]["truth"] == rows[i][t]["predicted"] for t in ids) / len(ids), 4)
        for i in inputs:
            alone = json.load(open(f"{work}/{task}-{i}.json"))
            pair = set(rows[i]) & set(rows["markers-markers"])  # the trials this input and the markers both kept
            line = {"task": task, "input": i, "model": alone["model"], "same_trials": len(common),
                    "accuracy_same_trials": accuracy(i, common), "pair_trials": len(pair),
                    "accuracy_pair": accuracy(i, pair), "markers_accuracy_pair": accuracy("markers-markers", pair),
                    "accuracy_own_trials": alone["accuracy"], "own_trials": alone["n"]}
            print(json.dumps(line))
            f.write(json.dumps(line) + "\n")
EOF
