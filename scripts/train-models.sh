#!/usr/bin/env bash
# Retrains the bundled classifier models (models/classifier-{weight,balance,strategy})
# on the default simulated corpus with the study's settings: full augmentation
# (x10), 400 epochs, Adam 1e-3, batch 64, dropout 0.5, best validation epoch
# kept. Each run publishes the next version of its model folder, with the
# training log beside the checkpoint.
#   scripts/train-models.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
threads=0
build=build/release
while (($#)); do
  case "$1" in
    --threads) threads=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
if [[ ! -x "$build/tools/motion-lab" ]]; then
  cmake --preset release
  cmake --build --preset release --target motion-lab
fi
for task in weight balance strategy; do
  start=$SECONDS
  "$build/tools/motion-lab" train classifier --task "$task" --epochs 400 --augment all --augment-factor 10 \
    --seed 1 --threads "$threads" --out "models/classifier-$task"
  echo "trained classifier-$task in $((SECONDS - start)) s"
done
