#!/usr/bin/env bash
# Trains the classifiers of each body tracker's point set
# (models/classifier-{weight,balance,strategy}-{kinect-v2,mediapipe-pose}) with
# the bundled classifiers' recipe (scripts/train-models.sh) on the default
# corpus simulated as that tracker (the default tracker effects,
# docs/point-sets.md) and read through its virtual markers. Each run publishes
# the next version of its folder through the promotion gate, whose reference
# set (reference.json, the markers' folders' one) is simulated as the tracker.
#   scripts/train-tracker-models.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
for set in kinect-v2 mediapipe-pose; do
  for task in weight balance strategy; do
    folder="models/classifier-$task-$set"
    mkdir -p "$folder"
    [[ -f $folder/reference.json ]] || cp "models/classifier-$task/reference.json" "$folder/reference.json"
    start=$SECONDS
    "$lab" train classifier --task "$task" --epochs 400 --augment all --augment-factor 10 \
      --patience 100 --seed 1 --threads "$threads" --point-set "$set" --out "$folder"
    echo "trained classifier-$task-$set in $((SECONDS - start)) s"
  done
done
