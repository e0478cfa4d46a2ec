#!/usr/bin/env bash
# Trains the study-layout conditional generator, models/generator-cond
# version 10, on the default simulated corpus with participants P03, P05 and
# P08 held out for validation: 60 epochs, n_critic 5, the auxiliary cell
# classifier (weight 0.5), the rigid output layer with the toes kept above
# the floor and the hands within reach (--output rigid-reach), the
# foot-contact loss (weight 5) and the scale augmentation about the floor
# with factors in 0.95-1.05; in build/generator-study (22 minutes on 2 free
# cores; deterministic for its seed and thread count: at --threads 2 the
# engine of commit 1aa8ba6 reproduces version 10 bit for bit, later engines sum
# the convolutions' input gradients in another order), then published into
# models/generator-cond with its duration model refitted and evaluated on the
# held-out participants, and evaluated on every participant of validation-2.
# The recipes of the earlier versions are in docs/results-history.md.
# Ctrl-C stops training cleanly; its weights stay in build/generator-study/interrupted.ckpt.
#   scripts/train-generator.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=models/generator-cond
work=build/generator-study
rm -rf "$work"
"$lab" train generator --epochs 60 --n-critic 5 --mismatch-weight 0 --aux-classifier-weight 0.5 \
  --output rigid-reach --foot-contact-weight 5 --scale-centre floor --scale-spread 0.05 --seed 1 --threads "$threads" --out "$work"
"$lab" publish generator --model "$work" --refit-durations --count 600 --threads "$threads" --out "$out"
"$lab" eval generator --model "$out" --count 600 --threads "$threads" --unseen-corpus validation-2 \
  --strategy-model models/classifier-strategy --json
