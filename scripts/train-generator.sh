#!/usr/bin/env bash
# Retrains the served conditional generator, models/generator-cond version 10
# (docs/results.md, "Generator v11 candidate": version 9's recipe without the
# matching-aware critic term), on the default simulated corpus with
# participants P03, P05 and P08 held out for validation:
#   60 epochs, n_critic 5, no matching-aware term (--mismatch-weight 0), the
#   auxiliary cell classifier (weight 0.5), the rigid output layer with the
#   toes kept above the floor and the hands within reach (--output
#   rigid-reach), the foot-contact loss (weight 5) and the scale augmentation
#   about the floor with factors in 0.95-1.05 (--scale-centre floor
#   --scale-spread 0.05); trained from scratch in build/generator-v11 (22
#   minutes on 2 free cores; version 10 was trained with --threads 2, which
#   reproduces it bit for bit), then published into models/generator-cond
#   with --force (so it serves: a generator has no accuracy gate,
#   docs/operations.md) with its duration model refitted and evaluated on the
#   held-out participants; finally evaluated on every participant of the
#   untouched test corpus (--unseen-corpus test, --json to stdout).
#   Versions 1-4 were trained by the commands in docs/results.md,
#   "Generator (issue 5)".
# Version 9 was the same with the hinged matching-aware critic
# (--mismatch-weight 0.5 --mismatch-margin 1); version 8 too, on the
# simulator before K1.
# Version 7 was the same with --aux-classifier-weight 1 --output rigid-grounded;
# version 6 also with the study's scale range (--scale-spread 0.15);
# version 5 with --aux-classifier-weight 3 --output rigid-markers and the
# study's scale centre and range (--scale-centre trunk --scale-spread 0.15).
# Ctrl-C stops training cleanly; its weights stay in build/generator-v11/interrupted.ckpt.
#   scripts/train-generator.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=models/generator-cond
work=build/generator-v11
rm -rf "$work"
"$lab" train generator --epochs 60 --n-critic 5 --mismatch-weight 0 --aux-classifier-weight 0.5 \
  --output rigid-reach --foot-contact-weight 5 --scale-centre floor --scale-spread 0.05 --seed 1 --threads "$threads" --out "$work"
"$lab" publish generator --model "$work" --refit-durations --count 600 --threads "$threads" --force --out "$out"
"$lab" eval generator --model "$out" --count 600 --threads "$threads" --unseen-corpus test \
  --strategy-model models/classifier-strategy --json
