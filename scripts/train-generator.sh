#!/usr/bin/env bash
# Retrains the bundled conditional generator (models/generator-cond) on the
# default simulated corpus as shipped (docs/results.md, "Generator"):
#   v1: WGAN-GP with the study's loss, 40 epochs, n_critic 5;
#   v2: v1 plus 40 epochs with the hinged matching-aware critic
#       (--mismatch-weight 0.5 --mismatch-margin 1);
#   v3: v2 plus 40 epochs with the auxiliary cell classifier as well
#       (--aux-classifier-weight 1), resumed from v2's training checkpoint
#       (weights and both Adam states).
# Each stage publishes the next version of models/generator-cond (about 16,
# 28 and 13 minutes on 2 cores; the first two under load), then v3 is
# evaluated (--json to stdout).
# Ctrl-C stops a stage cleanly and publishes what it has trained.
#   scripts/train-generator.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=models/generator-cond
"$lab" train generator --epochs 40 --n-critic 5 --seed 1 --threads "$threads" --out "$out"
"$lab" train generator --epochs 40 --n-critic 5 --mismatch-weight 0.5 --mismatch-margin 1 --resume "$out" \
  --seed 1 --threads "$threads" --out "$out"
"$lab" train generator --epochs 40 --n-critic 5 --mismatch-weight 0.5 --mismatch-margin 1 --aux-classifier-weight 1 \
  --resume "$out/training.ckpt" --seed 1 --threads "$threads" --out "$out"
"$lab" eval generator --model "$out" --count 600 --threads "$threads" --json
