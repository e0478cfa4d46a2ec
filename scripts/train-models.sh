#!/usr/bin/env bash
# Retrains the bundled classifier models (models/classifier-{weight,balance,strategy})
# on the default simulated corpus with the study's settings: full augmentation
# (x10), at most 400 epochs (stopping 100 epochs after the best validation
# epoch), Adam 1e-3, batch 64, dropout 0.5, best validation epoch kept. Each run publishes the next version of its model folder, with the
# training log beside the checkpoint, through the promotion gate (models/README.md).
#   scripts/train-models.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
for task in weight balance strategy; do
  start=$SECONDS
  "$lab" train classifier --task "$task" --epochs 400 --augment all --augment-factor 10 \
    --patience 100 --seed 1 --threads "$threads" --out "models/classifier-$task"
  echo "trained classifier-$task in $((SECONDS - start)) s"
done
