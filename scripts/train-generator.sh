#!/usr/bin/env bash
# Retrains the bundled conditional generator (models/generator-cond) on the
# default simulated corpus as shipped (docs/results.md, "Generator"):
#   v1: WGAN-GP with the study's loss, 40 epochs, n_critic 5;
#   v2: v1 plus 40 epochs with the hinged matching-aware critic
#       (--mismatch-weight 0.5 --mismatch-margin 1);
#   v3: v2 plus 40 epochs with the auxiliary cell classifier as well
#       (--aux-classifier-weight 1), resumed from v2's training checkpoint
#       (weights and both Adam states);
#   v4: v2 plus 8,125 critic steps with auxiliary weight 3 (trained in
#       build/generator-aux3, from a copy of v2's training checkpoint),
#       published with latent truncation 0.75 and the duration model's motion
#       term, and evaluated (motion-lab publish generator).
# Each training stage takes about 13-28 minutes on 2 cores (v4's 45 under
# load); then the served version is evaluated (--json to stdout).
# Each version goes into a folder that already has versions, so it is stored
# as a candidate (versions.json) until labelled or served by policy
# (docs/operations.md). Ctrl-C stops a stage cleanly; its weights stay in
# models/generator-cond/interrupted.ckpt (published only with --publish-interrupted).
#   scripts/train-generator.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=models/generator-cond
aux3=build/generator-aux3
"$lab" train generator --epochs 40 --n-critic 5 --seed 1 --threads "$threads" --out "$out"
"$lab" train generator --epochs 40 --n-critic 5 --mismatch-weight 0.5 --mismatch-margin 1 --resume "$out" \
  --seed 1 --threads "$threads" --out "$out"
mkdir -p "$aux3"
cp "$out/training.ckpt" "$aux3/v2-training.ckpt"
"$lab" train generator --epochs 40 --n-critic 5 --mismatch-weight 0.5 --mismatch-margin 1 --aux-classifier-weight 1 \
  --resume "$out/training.ckpt" --seed 1 --threads "$threads" --out "$out"
"$lab" train generator --epochs 40 --n-critic 5 --mismatch-weight 0.5 --mismatch-margin 1 --aux-classifier-weight 3 \
  --max-critic-steps 8125 --resume "$aux3/v2-training.ckpt" --seed 1 --threads "$threads" --out "$aux3"
"$lab" publish generator --model "$aux3" --truncation 0.75 --refit-durations --count 600 --threads "$threads" \
  --out "$out"
"$lab" eval generator --model "$out" --count 600 --threads "$threads" --json
